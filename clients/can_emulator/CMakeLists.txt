# walk-can-emulator: one process acting as every CAN motor node of a robot (the emulator of
# drivers/can/include/walk/can/node_emulator.hpp), on SocketCAN-less machines over the user-space bus.
add_executable(walk-can-emulator main.cpp)
target_link_libraries(walk-can-emulator PRIVATE walk_can CLI11::CLI11)
