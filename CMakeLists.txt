cmake_minimum_required(VERSION 3.25)
project(humanoid_walk VERSION 0.1.0 LANGUAGES C CXX)  # C is needed by idlc-generated sources

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Portable by default: -march=native binaries (and .deb files) die with an illegal instruction on a
# CPU without the build machine's instruction sets. README.md, "Portable builds", says what ON gains.
option(WALK_NATIVE "Optimise for the build machine's CPU (-march=native); the binaries then need that CPU" OFF)
option(WALK_BUILD_TESTS "Build tests and benchmarks" ON)
option(WALK_BUILD_PYTHON "Build the Python module humanoid_walk (pybind11, python/)" ON)
include(GNUInstallDirs)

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

# Where the robot descriptions, meshes and scenarios live in the build tree (the source tree); the
# installed copy is share/humanoid_walk (walk::dataDir(), engine/include/walk/model/data_dir.hpp).
set(WALK_DATA_DIR "${CMAKE_SOURCE_DIR}")

add_subdirectory(engine)
add_subdirectory(drivers)   # hardware I/O and its threads, outside the pure engine (drivers/can)
add_subdirectory(clients)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
add_subdirectory(examples)
if(WALK_BUILD_PYTHON)
  # Debian's interpreter (its numpy and pytest come from apt), unless one is named.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  add_subdirectory(python)
endif()
if(WALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
  # Installs into a temporary prefix, builds tests/install/consumer against the installed package
  # (find_package) and walks a route with it on a walk-server started from that prefix.
  add_test(NAME install_find_package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/consumer)
  set_tests_properties(install_find_package PROPERTIES LABELS install TIMEOUT 900 RUN_SERIAL TRUE)
endif()

# ---- Install: programs, libraries, headers, data, the CMake package, pkg-config, CPack --------
# The data keeps the source tree's layout under share/humanoid_walk (walk::dataDir()).
set(WALK_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/humanoid_walk)
install(DIRECTORY meshes scenarios DESTINATION ${WALK_INSTALL_DATADIR})
install(DIRECTORY server/config DESTINATION ${WALK_INSTALL_DATADIR}/server)
install(DIRECTORY clients/can_tools/config DESTINATION ${WALK_INSTALL_DATADIR}/clients/can_tools)
install(DIRECTORY engine/include/walk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# A program built against an engine compiled with -march=native must use the same instruction
# sets (Eigen's alignment of fixed-size types depends on them).
if(WALK_NATIVE)
  target_compile_options(walk_engine INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()

include(CMakePackageConfigHelpers)
set(WALK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/humanoid_walk)
install(EXPORT humanoid_walkTargets NAMESPACE humanoid_walk:: DESTINATION ${WALK_CMAKE_DIR})
configure_package_config_file(cmake/humanoid_walkConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/humanoid_walkConfig.cmake INSTALL_DESTINATION ${WALK_CMAKE_DIR}
  PATH_VARS WALK_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/humanoid_walkConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/humanoid_walkConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/humanoid_walkConfigVersion.cmake DESTINATION ${WALK_CMAKE_DIR})
# pkg-config: the client library (the engine's static libraries are for CMake users).
file(RELATIVE_PATH WALK_PC_PREFIX_FROM_PCFILEDIR ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/humanoid_walk_client.pc.in ${CMAKE_CURRENT_BINARY_DIR}/humanoid_walk_client.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/humanoid_walk_client.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# cpack -G DEB (in the build folder): humanoid-walk_<version>_<arch>.deb, installed under /usr.
# Configure with -DCMAKE_INSTALL_PREFIX=/usr for a package, so that programs of your own linked
# against its engine find the data without the executable-relative rule (docs/INSTALL.md).
set(CPACK_PACKAGE_NAME humanoid-walk)
set(CPACK_PACKAGE_VENDOR "humanoid_walk developers")
set(CPACK_PACKAGE_CONTACT "humanoid_walk developers <humanoid-walk@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Humanoid walking server (LQSI pattern generator, whole-body IK, Bullet) with DDS, C++ and Python clients")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The headers and CMake package need the engine's development packages; the programs need only
# the shared libraries that dpkg-shlibdeps finds.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libbullet-dev, libbullet-extras-dev, libassimp-dev, liburdfdom-dev, libyaml-cpp-dev, nlohmann-json3-dev, cyclonedds-dev")
# The Python module (lib/python3/dist-packages) is built for this Python version.
if(WALK_BUILD_PYTHON)
  math(EXPR WALK_PYTHON_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${WALK_PYTHON_NEXT_MINOR}), python3-numpy")
endif()
set(CPACK_GENERATOR DEB)
include(CPack)
