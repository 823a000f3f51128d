# walk-sim: the headless scenario runner (issue 5). Thin: the run logic is walk::scenario::ScenarioRun
# in the engine; this tool only reads arguments, prints the table and writes the report and plots.
# The campaign runner, shards and merge (campaign.hpp) and the output helpers are a library so
# that tests/campaign can test them.
add_library(walk_sim_campaign STATIC campaign.cpp sim_output.cpp trajectory.cpp)
target_include_directories(walk_sim_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(walk_sim_campaign PUBLIC walk_scenario walk_plot yaml-cpp nlohmann_json::nlohmann_json)
add_executable(walk-sim main.cpp height_sweep.cpp)
target_link_libraries(walk-sim PRIVATE walk_sim_campaign CLI11::CLI11)

if(WALK_BUILD_TESTS)
  # A bad scenario file exits non-zero naming the file and the field.
  add_test(NAME walk_sim_rejects_bad_scenario
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:walk-sim>
      -DIN=${CMAKE_SOURCE_DIR}/tests/scenario/data/bad_field.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/walk_sim_bad.out
      "-DREGEX=bad_field.yaml: expect: field 'goal_tolerance_m' = -1 must be > 0"
      -P ${CMAKE_SOURCE_DIR}/tests/scenario/expect_failure.cmake)
  set_tests_properties(walk_sim_rejects_bad_scenario PROPERTIES LABELS scenario)
  # The height sweep names a bad feedback variant and a bad acceleration range (before any walk).
  add_test(NAME walk_sim_height_sweep_rejects_bad_variant
    COMMAND walk-sim height-sweep --robot small --feedback open,bogus --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad)
  set_tests_properties(walk_sim_height_sweep_rejects_bad_variant PROPERTIES LABELS scenario
    PASS_REGULAR_EXPRESSION "feedback variant 'bogus' is not full, zmp or open")
  add_test(NAME walk_sim_height_sweep_rejects_bad_range
    COMMAND walk-sim height-sweep --robot small --from 5 --to 2 --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad)
  set_tests_properties(walk_sim_height_sweep_rejects_bad_range PROPERTIES LABELS scenario
    PASS_REGULAR_EXPRESSION "need 0 < --from <= --to and --step > 0 \\(got from 5")
endif()

if(WALK_BUILD_TESTS)
  # A small campaign (3 runs) locally and as 2 shards: identical per-index results after the merge;
  # a merge missing a shard names the missing index (tests/campaign/campaign_shards_test.sh).
  add_test(NAME walk_sim_campaign_shards
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/campaign/campaign_shards_test.sh $<TARGET_FILE:walk-sim>
      ${CMAKE_CURRENT_BINARY_DIR}/campaign_shards ${CMAKE_SOURCE_DIR})
  set_tests_properties(walk_sim_campaign_shards PROPERTIES LABELS scenario TIMEOUT 900)
  add_test(NAME walk_sim_campaign_rejects_bad_shard
    COMMAND walk-sim campaign --robot small --count 2 --shard 2/2 --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_bad)
  set_tests_properties(walk_sim_campaign_rejects_bad_shard PROPERTIES LABELS scenario
    PASS_REGULAR_EXPRESSION "shard '2/2': need 0 <= I < N")
endif()
