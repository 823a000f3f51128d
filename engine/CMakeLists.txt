# walk_engine: the robotics library (Eigen only at its interface). No threads, no I/O beyond
# loading files. One algorithm per file under src/<area>/; sources are collected by glob so
# that adding an algorithm needs no edit here.
#   src/sim/  -> walk_sim: everything that touches Bullet (double precision).
file(GLOB_RECURSE WALK_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER WALK_ENGINE_SOURCES EXCLUDE REGEX "/src/sim/")
add_library(walk_engine STATIC ${WALK_ENGINE_SOURCES})
target_include_directories(walk_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(walk_engine
  PUBLIC Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model assimp::assimp yaml-cpp)
target_compile_definitions(walk_engine PUBLIC WALK_DATA_DIR="${WALK_DATA_DIR}")

file(GLOB_RECURSE WALK_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/*.cpp)
if(WALK_SIM_SOURCES)
  add_library(walk_sim STATIC ${WALK_SIM_SOURCES})
  target_link_libraries(walk_sim PUBLIC walk_engine PkgConfig::BULLET)
endif()
