# walk-cli: the command-line client of walk-server (load, route, steps, terrain, pause, resume,
# abort, status, watch). The server directory defines walk_server (added after clients/; CMake
# resolves the target name at generation time).
find_package(CycloneDDS REQUIRED)
add_executable(walk-cli walk_cli.cpp)
target_link_libraries(walk-cli PRIVATE walk_server CLI11::CLI11 yaml-cpp)
