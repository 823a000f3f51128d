# Runs `${CMD} run ${IN} --out ${OUT}` and passes when it exits non-zero with a message matching
# ${REGEX} (walk_sim_rejects_* tests).
execute_process(COMMAND ${CMD} run ${IN} --out ${OUT} --no-plots
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "walk-sim accepted ${IN} (exit 0); output:\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "walk-sim exit ${rc} but the output does not match '${REGEX}':\n${out}${err}")
endif()
message(STATUS "rejected as expected (exit ${rc})")
