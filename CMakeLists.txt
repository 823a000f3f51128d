cmake_minimum_required(VERSION 3.25)
project(humanoid_walk VERSION 0.1.0 LANGUAGES C CXX)  # C is needed by idlc-generated sources

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WALK_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(WALK_BUILD_TESTS "Build tests and benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false positives inside Eigen's AVX/AVX-512 kernels and libstdc++'s string.
  add_compile_options(-Wno-maybe-uninitialized -Wno-restrict)
endif()
if(WALK_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

# Where the robot descriptions, meshes and scenarios live (the source tree).
set(WALK_DATA_DIR "${CMAKE_SOURCE_DIR}")

add_subdirectory(engine)
add_subdirectory(clients)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(WALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()
