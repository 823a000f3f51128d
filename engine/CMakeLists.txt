# The engine: robotics libraries with no threads and no I/O beyond loading files (the CAN driver,
# with its sockets, poll loops, threads and wall clock, is drivers/can/).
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
#   hw          kinematics                 the seam to the robot: RobotInterface, joint state / command, sensor readings, servo gains
#   sim         hw, dynamics, terrain (+ Bullet f64)  Bullet world, multibody from a Model, simulated motors and sensors, SimulatedRobot
#   control     gait, hw                   closed-loop walking: ZMP feedback on the LQSI, stabiliser, per-cycle IK (no sim, no Bullet)
#   scenario    control, sim, gait, terrain, cog_opt  scenario files (YAML), route -> footsteps, headless scenario runs
#   cog_opt     gait, dynamics             optimised COG height (chapter 5): cost, derivative, optimiser, database
set(WALK_AREA_DEPS_model "")
set(WALK_AREA_DEPS_kinematics walk_model)
set(WALK_AREA_DEPS_dynamics walk_kinematics)
set(WALK_AREA_DEPS_lqsi "")
set(WALK_AREA_DEPS_terrain yaml-cpp)
set(WALK_AREA_DEPS_ik walk_kinematics)
set(WALK_AREA_DEPS_gait walk_lqsi walk_ik walk_dynamics walk_terrain yaml-cpp)
set(WALK_AREA_DEPS_hw walk_kinematics)
set(WALK_AREA_DEPS_sim walk_hw walk_dynamics walk_terrain PkgConfig::BULLET)
set(WALK_AREA_DEPS_control walk_gait walk_hw)
set(WALK_AREA_DEPS_scenario walk_control walk_sim walk_gait walk_terrain walk_cog_opt yaml-cpp nlohmann_json::nlohmann_json)
set(WALK_AREA_DEPS_cog_opt walk_gait walk_dynamics)

add_library(walk_engine INTERFACE)
set(WALK_AREAS model kinematics dynamics lqsi terrain ik gait hw sim control scenario cog_opt)
foreach(area ${WALK_AREAS})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  if(sources)
    add_library(walk_${area} STATIC ${sources})
    target_include_directories(walk_${area} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(walk_${area} PUBLIC Eigen3::Eigen)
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
# The controller reaches the robot through hw/ only: its link closure holds neither the simulator
# nor Bullet (cmake/link_closure.cmake; the ctest control_links_no_bullet checks it again, with
# the includes of engine/src/control and engine/include/walk/control).
include(${PROJECT_SOURCE_DIR}/cmake/link_closure.cmake)
walk_link_closure(walk_control WALK_CONTROL_LINK_CLOSURE)
foreach(forbidden walk_sim PkgConfig::BULLET)
  if(forbidden IN_LIST WALK_CONTROL_LINK_CLOSURE)
    message(FATAL_ERROR "walk_control links ${forbidden} (closure: ${WALK_CONTROL_LINK_CLOSURE}): the controller must reach the robot through hw/ only")
  endif()
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/walk_control_link_closure.txt "${WALK_CONTROL_LINK_CLOSURE}\n")

# Where the data is at run time (walk::dataDir(), data_dir.hpp): the source tree and the install
# prefix are compiled into this one file only.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/model/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "WALK_SOURCE_DATA_DIR=\"${WALK_DATA_DIR}\";WALK_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/humanoid_walk\"")
# File loading is private to the model area.
target_link_libraries(walk_model PRIVATE urdfdom::urdfdom_model assimp::assimp yaml-cpp)

# Install (the package humanoid_walk, top-level CMakeLists.txt): each area library as
# humanoid_walk::<area> under lib/humanoid_walk/, walk_engine as humanoid_walk::engine.
foreach(area ${WALK_AREAS})
  if(TARGET walk_${area})
    set_target_properties(walk_${area} PROPERTIES EXPORT_NAME ${area})
    install(TARGETS walk_${area} EXPORT humanoid_walkTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/humanoid_walk)
  endif()
endforeach()
set_target_properties(walk_engine PROPERTIES EXPORT_NAME engine)
install(TARGETS walk_engine EXPORT humanoid_walkTargets)
