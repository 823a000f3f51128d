# One GoogleTest executable per area: tests/<area>/*.cpp -> test_<area>, linked with the engine
# library of the same area (walk_<area>) when there is one, else with all of walk_engine;
# WALK_TEST_LIBS_<area> adds more.
# tests/support/ holds shared test helpers (headers, plus sources linked into every test).
# tests/bench/*.cpp -> walk-bench, the project's Google Benchmark executable.
include(GoogleTest)
set(WALK_TEST_LIBS_model walk_kinematics)
set(WALK_TEST_LIBS_dynamics walk_sim)
set(WALK_TEST_LIBS_control walk_sim)  # the tests stand the controller in the simulated world
set(WALK_TEST_LIBS_plot walk_plot PkgConfig::CAIRO)
set(WALK_TEST_LIBS_can walk_gait walk_control walk_scenario)  # test_walk_hil: the scenario rig
set(WALK_TEST_LIBS_cog_opt walk_scenario)
set(WALK_TEST_LIBS_security walk_server)
set(WALK_TEST_LIBS_ros walk_server)
set(WALK_TEST_LIBS_campaign walk_sim_campaign)

file(GLOB WALK_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(walk_test_support STATIC ${WALK_TEST_SUPPORT_SOURCES})
target_include_directories(walk_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(walk_test_support PUBLIC walk_model)
target_compile_definitions(walk_test_support PUBLIC
  WALK_BINARY_DIR="${CMAKE_BINARY_DIR}" WALK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

file(GLOB WALK_TEST_AREAS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${WALK_TEST_AREAS})
  get_filename_component(area ${area_dir} NAME)
  if(NOT IS_DIRECTORY ${area_dir} OR area STREQUAL "support" OR area STREQUAL "bench")
    continue()
  endif()
  file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/*.cpp)
  if(NOT area_sources)
    continue()
  endif()
  add_executable(test_${area} ${area_sources})
  set(area_libs walk_engine)
  if(TARGET walk_${area})
    set(area_libs walk_${area})
  endif()
  target_link_libraries(test_${area} PRIVATE walk_test_support ${area_libs} ${WALK_TEST_LIBS_${area}}
    GTest::gtest_main GTest::gmock)
  gtest_discover_tests(test_${area} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR} PROPERTIES LABELS ${area})
endforeach()

# The controller reaches the robot through hw/ only: no simulator, no Bullet in its link closure or
# its includes (cmake/check_control_seam.cmake; engine/CMakeLists.txt checks the closure at configure time).
add_test(NAME control_links_no_bullet COMMAND ${CMAKE_COMMAND} -DCLOSURE=${CMAKE_BINARY_DIR}/walk_control_link_closure.txt
  -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/check_control_seam.cmake)
set_tests_properties(control_links_no_bullet PROPERTIES LABELS control)

# test_model runs the walk-model tool: build it along with the tests.
if(TARGET test_model AND TARGET walk-model)
  add_dependencies(test_model walk-model)
endif()

file(GLOB WALK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(WALK_BENCH_SOURCES)
  add_executable(walk-bench ${WALK_BENCH_SOURCES})
  target_link_libraries(walk-bench PRIVATE walk_test_support walk_engine walk_can walk_plot benchmark::benchmark_main)
  if(TARGET walk_server)
    target_link_libraries(walk-bench PRIVATE walk_server)  # bench_server.cpp, bench_security.cpp
    add_dependencies(walk-bench walk-server)
  endif()
  if(TARGET walk_viewer)
    target_link_libraries(walk-bench PRIVATE walk_viewer)  # bench_viewer.cpp
    target_compile_definitions(walk-bench PRIVATE WALK_HAVE_VIEWER=1)
  endif()
  # Smoke run: every benchmark once, so a crash in a benchmark fails CI (timings come from
  # running walk-bench by hand, see docs/PERFORMANCE.md).
  add_test(NAME bench_smoke COMMAND walk-bench --benchmark_min_time=0.001 --benchmark_repetitions=1)
  set_tests_properties(bench_smoke PROPERTIES LABELS bench)
endif()

# test_can spawns the CAN emulator tool once (tests/can/test_emulator_tool.cpp).
if(TARGET test_can AND TARGET walk-can-emulator)
  add_dependencies(test_can walk-can-emulator)
  target_compile_definitions(test_can PRIVATE WALK_CAN_EMULATOR="$<TARGET_FILE:walk-can-emulator>")
endif()

# test_security starts walk-server with DDS Security (tests/security, docs/SECURITY.md).
if(TARGET test_security AND TARGET walk-server)
  add_dependencies(test_security walk-server)
endif()

# tests/ros: the C client written from docs/DDS.md (ROS 2 default QoS and naming), its own copy of
# the generated C types, and the walk-server it walks.
if(TARGET test_ros AND TARGET walk-server)
  find_package(CycloneDDS REQUIRED)
  idlc_generate(TARGET walk_route_c_idl FILES ${PROJECT_SOURCE_DIR}/server/idl/walk_msgs.idl DEFAULT_EXTENSIBILITY final)
  add_executable(walk-route-c ${CMAKE_CURRENT_SOURCE_DIR}/ros/c_client/walk_route_c.c)
  target_link_libraries(walk-route-c PRIVATE walk_route_c_idl CycloneDDS::ddsc m)
  add_dependencies(test_ros walk-server walk-route-c)
  target_compile_definitions(test_ros PRIVATE WALK_ROUTE_C="$<TARGET_FILE:walk-route-c>")
endif()
