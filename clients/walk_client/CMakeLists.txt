# humanoid_walk::client (docs/CLIENT.md): the C++ client library of walk-server, a shared library
# libhumanoid_walk_client.so whose header (include/walk/client/walk_client.hpp) needs only Eigen.
# It is a layer over walk::server::Client: the client side of the server's sources (the DDS types,
# conversions, topics, domain) is compiled again here as position-independent code, so that the
# shared library and the Python module (python/) can hold it; the server itself stays static.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET walk_client_dds_idl FILES ${PROJECT_SOURCE_DIR}/server/idl/walk_msgs.idl DEFAULT_EXTENSIBILITY final)
set(WALK_CLIENT_SERVER_SOURCES client.cpp dds_convert.cpp dds_domain.cpp dds_security.cpp topics.cpp requests.cpp events.cpp)
list(TRANSFORM WALK_CLIENT_SERVER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/server/src/)
# The scenario topic carries the server's terrain (walk::terrain::Terrain, self-contained).
add_library(walk_client_objects OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/src/walk_client.cpp ${WALK_CLIENT_SERVER_SOURCES}
  ${PROJECT_SOURCE_DIR}/engine/src/terrain/terrain.cpp)
set_target_properties(walk_client_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Cyclone's DDS Security plugins (docs/SECURITY.md), where Debian's libddsc0debian puts them.
find_path(WALK_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
  NO_DEFAULT_PATH)
if(NOT WALK_DDS_SECURITY_PLUGIN_DIR)
  set(WALK_DDS_SECURITY_PLUGIN_DIR "")
endif()
target_compile_definitions(walk_client_objects PRIVATE WALK_DDS_SECURITY_PLUGIN_DIR="${WALK_DDS_SECURITY_PLUGIN_DIR}")
target_include_directories(walk_client_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/server/include ${PROJECT_SOURCE_DIR}/engine/include)
# The generated walk_msgs.c/.h (the INTERFACE sources of walk_client_dds_idl are compiled here).
target_link_libraries(walk_client_objects PUBLIC Eigen3::Eigen PRIVATE walk_client_dds_idl CycloneDDS::ddsc spdlog::spdlog)

add_library(walk_client SHARED)
target_link_libraries(walk_client PUBLIC Eigen3::Eigen PRIVATE walk_client_objects CycloneDDS::ddsc)
target_include_directories(walk_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(walk_client PROPERTIES OUTPUT_NAME humanoid_walk_client EXPORT_NAME client
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
add_library(humanoid_walk::client ALIAS walk_client)

install(TARGETS walk_client EXPORT humanoid_walkTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/walk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
