# The walking server (issue 6): the DDS interface (IDL -> C types with idlc), the C++ library
# walk_server (validation, control authority, session, loop clock, DDS endpoint, client helper) and
# the executable walk-server. Uses Cyclone DDS 0.10 (C API).
find_package(CycloneDDS REQUIRED)

# Generated C types, wrapped in one static C library (the generated .c is not valid C++).
idlc_generate(TARGET walk_dds_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/walk_msgs.idl DEFAULT_EXTENSIBILITY final)
add_library(walk_dds_types STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/dds_types_anchor.c)
target_link_libraries(walk_dds_types PRIVATE walk_dds_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(walk_dds_types PUBLIC $<TARGET_PROPERTY:walk_dds_idl,INTERFACE_INCLUDE_DIRECTORIES>)

# A second type with a request topic's name, used by the tests to publish foreign samples.
idlc_generate(TARGET walk_dds_test_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/walk_test_msgs.idl DEFAULT_EXTENSIBILITY final)
add_library(walk_dds_test_types STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/dds_types_anchor.c)
target_link_libraries(walk_dds_test_types PRIVATE walk_dds_test_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(walk_dds_test_types PUBLIC $<TARGET_PROPERTY:walk_dds_test_idl,INTERFACE_INCLUDE_DIRECTORIES>)

find_package(Threads REQUIRED)
# DDS Security (docs/SECURITY.md): OpenSSL's libcrypto names remote identities (identity_check.cpp);
# Cyclone's security plugins are found where Debian's libddsc0debian puts them.
find_package(OpenSSL REQUIRED)
find_path(WALK_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
  NO_DEFAULT_PATH)
if(NOT WALK_DDS_SECURITY_PLUGIN_DIR)
  message(STATUS "DDS Security plugins not found: walk-server --security needs WALK_DDS_SECURITY_PLUGINS at run time")
  set(WALK_DDS_SECURITY_PLUGIN_DIR "")
endif()
file(GLOB WALK_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM WALK_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
add_library(walk_server STATIC ${WALK_SERVER_SOURCES})
target_include_directories(walk_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walk_server PUBLIC walk_dds_types walk_gait walk_sim walk_terrain yaml-cpp Threads::Threads spdlog::spdlog
  PRIVATE OpenSSL::Crypto)
target_compile_definitions(walk_server PRIVATE WALK_DDS_SECURITY_PLUGIN_DIR="${WALK_DDS_SECURITY_PLUGIN_DIR}")
foreach(area control scenario can)
  if(TARGET walk_${area})
    target_link_libraries(walk_server PUBLIC walk_${area})
  endif()
endforeach()

add_executable(walk-server ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
target_link_libraries(walk-server PRIVATE walk_server CLI11::CLI11)

# tests/server links the foreign type too (tests/CMakeLists.txt reads WALK_TEST_LIBS_<area>).
set(WALK_TEST_LIBS_server walk_dds_test_types PARENT_SCOPE)

# The tools that start their own server find the one built with this tree.
target_compile_definitions(walk_server PRIVATE WALK_SERVER_EXECUTABLE="$<TARGET_FILE:walk-server>")
if(TARGET walk_plot)
  target_link_libraries(walk_server PUBLIC walk_plot)
endif()

# walk-security (a bash script over openssl): copied into the build tree beside walk-server.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/tools/walk-security ${CMAKE_CURRENT_BINARY_DIR}/walk-security COPYONLY)

# Install: the server program (its data: top-level CMakeLists.txt, share/humanoid_walk).
install(TARGETS walk-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/tools/walk-security DESTINATION ${CMAKE_INSTALL_BINDIR})
