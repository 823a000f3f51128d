# walk-model: load a URDF and print what the engine makes of it (text or JSON).
add_executable(walk-model walk_model.cpp)
target_link_libraries(walk-model PRIVATE walk_kinematics CLI11::CLI11 nlohmann_json::nlohmann_json)
