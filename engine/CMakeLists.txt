# The engine: robotics libraries with no threads and no I/O beyond loading files.
# One library per area, one algorithm per file under src/<area>/ (collected by glob, so adding an
# algorithm needs no edit here). `walk_engine` links every area.
#
#   area        depends on                 what
#   model       -                          Model, Pose, URDF + mesh loading
#   kinematics  model                      forward kinematics, Jacobians, F-Jacobian, momentum
#   dynamics    kinematics                 Newton-Euler, momentum
#   lqsi        -                          varying-height pendulum, LQSI, preview and tracking baselines
#   sim         dynamics (+ Bullet f64)    Bullet world, multibody from a Model
set(WALK_AREA_DEPS_model "")
set(WALK_AREA_DEPS_kinematics walk_model)
set(WALK_AREA_DEPS_dynamics walk_kinematics)
set(WALK_AREA_DEPS_lqsi "")
set(WALK_AREA_DEPS_sim walk_dynamics PkgConfig::BULLET)

add_library(walk_engine INTERFACE)
foreach(area model kinematics dynamics lqsi sim)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_library(walk_${area} STATIC ${sources})
  target_include_directories(walk_${area} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(walk_${area} PUBLIC Eigen3::Eigen ${WALK_AREA_DEPS_${area}})
  target_compile_definitions(walk_${area} PUBLIC WALK_DATA_DIR="${WALK_DATA_DIR}")
  target_link_libraries(walk_engine INTERFACE walk_${area})
endforeach()
# File loading is private to the model area.
target_link_libraries(walk_model PRIVATE urdfdom::urdfdom_model assimp::assimp)
