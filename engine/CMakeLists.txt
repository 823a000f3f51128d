# The engine: robotics libraries with no threads and no I/O beyond loading files.
# One library per area, one algorithm per file under src/<area>/ (collected by glob, so adding an
# algorithm needs no edit here). `walk_engine` links every area.
#
#   area        depends on                 what
#   model       -                          Model, Pose, URDF + mesh loading
#   kinematics  model                      forward kinematics, Jacobians, F-Jacobian, momentum
#   dynamics    kinematics                 Newton-Euler, momentum
#   lqsi        -                          varying-height pendulum, LQSI, preview and tracking baselines
#   terrain     -                          terrain objects, ground height and clearance queries
#   ik          kinematics                 whole-body IK (RDLS, WLN, RWLN) on the global Jacobian
#   gait        lqsi, ik, dynamics, terrain  footstep plans, SSP/DSP schedule, references, walk planner
#   sim         dynamics, terrain (+ Bullet f64)  Bullet world, multibody from a Model, simulated motors and sensors
#   control     gait, sim                  closed-loop walking: ZMP feedback on the LQSI, stabiliser, per-cycle IK
#   scenario    control, gait, terrain, cog_opt  scenario files (YAML), route -> footsteps, headless scenario runs
#   can         model, sim                 CAN transports (SocketCAN, user-space bus), CANopen master, motor backend, Bullet plant
#   cog_opt     gait, dynamics             optimised COG height (chapter 5): cost, derivative, optimiser, database
set(WALK_AREA_DEPS_model "")
set(WALK_AREA_DEPS_kinematics walk_model)
set(WALK_AREA_DEPS_dynamics walk_kinematics)
set(WALK_AREA_DEPS_lqsi "")
set(WALK_AREA_DEPS_terrain yaml-cpp)
set(WALK_AREA_DEPS_ik walk_kinematics)
set(WALK_AREA_DEPS_gait walk_lqsi walk_ik walk_dynamics walk_terrain yaml-cpp)
set(WALK_AREA_DEPS_sim walk_dynamics walk_terrain PkgConfig::BULLET)
set(WALK_AREA_DEPS_control walk_gait walk_sim)
set(WALK_AREA_DEPS_scenario walk_control walk_gait walk_terrain walk_cog_opt yaml-cpp nlohmann_json::nlohmann_json)
set(WALK_AREA_DEPS_can walk_model walk_sim yaml-cpp)
set(WALK_AREA_DEPS_cog_opt walk_gait walk_dynamics)

add_library(walk_engine INTERFACE)
set(WALK_AREAS model kinematics dynamics lqsi terrain ik gait sim control scenario can cog_opt)
foreach(area ${WALK_AREAS})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  if(sources)
    add_library(walk_${area} STATIC ${sources})
    target_include_directories(walk_${area} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(walk_${area} PUBLIC Eigen3::Eigen)
    target_compile_definitions(walk_${area} PUBLIC WALK_DATA_DIR="${WALK_DATA_DIR}")
    target_link_libraries(walk_engine INTERFACE walk_${area})
  endif()
endforeach()
# Dependencies, once every area library exists (an area with no sources yet is skipped).
foreach(area ${WALK_AREAS})
  if(TARGET walk_${area})
    foreach(dep ${WALK_AREA_DEPS_${area}})
      if(TARGET ${dep})
        target_link_libraries(walk_${area} PUBLIC ${dep})
      endif()
    endforeach()
  endif()
endforeach()
# File loading is private to the model area.
target_link_libraries(walk_model PRIVATE urdfdom::urdfdom_model assimp::assimp yaml-cpp)
