# One GoogleTest executable per area: tests/<area>/*.cpp -> test_<area>, linked with the engine
# library of the same area (walk_<area>) when there is one, else with all of walk_engine;
# WALK_TEST_LIBS_<area> adds more.
# tests/support/ holds shared test helpers (headers, plus sources linked into every test).
# tests/bench/*.cpp -> walk-bench, the project's Google Benchmark executable.
include(GoogleTest)
set(WALK_TEST_LIBS_model walk_kinematics)
set(WALK_TEST_LIBS_dynamics walk_sim)
set(WALK_TEST_LIBS_plot walk_plot PkgConfig::CAIRO)
set(WALK_TEST_LIBS_can walk_gait walk_control)
set(WALK_TEST_LIBS_cog_opt walk_scenario)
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

# test_model runs the walk-model tool: build it along with the tests.
if(TARGET test_model AND TARGET walk-model)
  add_dependencies(test_model walk-model)
endif()

file(GLOB WALK_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(WALK_BENCH_SOURCES)
  add_executable(walk-bench ${WALK_BENCH_SOURCES})
  target_link_libraries(walk-bench PRIVATE walk_test_support walk_engine walk_plot benchmark::benchmark_main)
  if(TARGET walk_server)
    target_link_libraries(walk-bench PRIVATE walk_server)  # bench_server.cpp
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
