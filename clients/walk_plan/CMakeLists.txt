# walk-plan: offline planning tool. One file per subcommand (cmd_<name>.cpp), each registering
# itself with the command registry; main.cpp only dispatches. A new subcommand is a new
# cmd_<name>.cpp here (picked up by the glob) plus the libraries it needs below.
file(GLOB WALK_PLAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(walk-plan ${WALK_PLAN_SOURCES})
target_link_libraries(walk-plan PRIVATE walk_lqsi walk_plot CLI11::CLI11)

if(WALK_BUILD_TESTS)
  # End-to-end checks of the command line. Each case is "input file|regex the error must match":
  # walk_plan_expect_failures(<test prefix> <label> <data dir> <check script> <input variable> cases...)
  function(walk_plan_expect_failures prefix label data check input_var)
    foreach(case_regex ${ARGN})
      string(REPLACE "|" ";" parts "${case_regex}")
      list(GET parts 0 file)
      list(GET parts 1 regex)
      get_filename_component(name ${file} NAME_WE)
      add_test(NAME ${prefix}_${name}
        COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:walk-plan> -D${input_var}=${data}/${file}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${prefix}_${name}.out "-DREGEX=${regex}" -P ${check})
      set_tests_properties(${prefix}_${name} PROPERTIES LABELS ${label})
    endforeach()
  endfunction()

  # walk-plan lqsi: bad input must exit non-zero naming row and column.
  walk_plan_expect_failures(walk_plan_rejects lqsi ${CMAKE_SOURCE_DIR}/tests/lqsi/data
    ${CMAKE_SOURCE_DIR}/tests/lqsi/expect_failure.cmake IN
    "missing_column.csv|missing column 'zmp_y'"
    "uneven_t.csv|row 3 \\(line 4\\), column 't'"
    "nan.csv|row 2 \\(line 3\\), column 'zmp_x'.*not finite"
    "cog_below_ground.csv|row 4 \\(line 5\\), column 'cog_z'"
    "not_csv.png|not a CSV")
endif()

# walk-plan steps / ik-iterations: footstep plan -> gait -> whole-body IK (walk_gait).
target_link_libraries(walk-plan PRIVATE walk_gait)
if(WALK_BUILD_TESTS)
  set(_steps_data ${CMAKE_SOURCE_DIR}/tests/walk/data)
  set(_steps_check ${CMAKE_SOURCE_DIR}/tests/walk/steps_check.cmake)
  # Good plan: 0.5 s + 4 x 0.5 s + 0.5 s at 5 ms = 601 samples as requested; its first step moves
  # r_knee_pitch at 7.21 rad/s (limit 7.00), so that step is re-timed x1.06: 607 samples.
  add_test(NAME walk_plan_steps_writes_trajectory
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:walk-plan> -DPLAN=${_steps_data}/good_small_4.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/steps_good_small_4.csv -DROWS=607
      -DJOINTS=l_hip_yaw,l_knee_pitch,l_ankle_roll,r_hip_yaw,r_knee_pitch,r_ankle_roll -P ${_steps_check})
  set_tests_properties(walk_plan_steps_writes_trajectory PROPERTIES LABELS walk)
  # --keep-timing: the same plan at the requested timing is refused, naming the joint and the sample.
  add_test(NAME walk_plan_steps_keep_timing_refuses_too_fast_joint
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:walk-plan> -DPLAN=${_steps_data}/good_small_4.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/steps_good_small_4_kept.csv -DARGS=--keep-timing
      "-DREGEX=refused: joint velocity limit exceeded: joint 'r_knee_pitch' at sample [0-9]+ \\(t = [0-9.]+ s\\): 7\\.[0-9]+ rad/s, limit 7\\.00 rad/s"
      -P ${_steps_check})
  set_tests_properties(walk_plan_steps_keep_timing_refuses_too_fast_joint PROPERTIES LABELS walk)
  # Bad plans are rejected before any solving, naming the step.
  walk_plan_expect_failures(walk_plan_steps_rejects walk ${_steps_data} ${_steps_check} PLAN
    "bad_reach.yaml|step 1: .*beyond the leg's reach"
    "bad_step_height.yaml|step 0: .*above the stance foot, beyond the robot's step"
    "bad_nan.yaml|step 2: field 'yaw' is NaN"
    "bad_missing_field.yaml|step 1: missing field 'side'"
    "bad_overlap.yaml|step 1: overlaps the other foot")
endif()

# walk-plan optimize-cz: the COG-height optimisation (walk_cog_opt).
target_link_libraries(walk-plan PRIVATE walk_cog_opt)
