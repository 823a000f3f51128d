# A project of its own, built by tests/install/install_test.sh against an installed humanoid_walk:
# only find_package(humanoid_walk) (CMAKE_PREFIX_PATH = the prefix) tells it where things are.
cmake_minimum_required(VERSION 3.25)
project(humanoid_walk_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(humanoid_walk 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE humanoid_walk::client humanoid_walk::engine humanoid_walk::can)  # can: the exported CAN driver
target_compile_definitions(consumer PRIVATE HUMANOID_WALK_DATA_DIR="${humanoid_walk_DATA_DIR}")
