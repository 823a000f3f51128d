# Runs `${CMD} lqsi --in ${IN} --out ${OUT}` and passes when it exits non-zero with a message
# matching ${REGEX} (used by the walk_plan_rejects_* tests).
execute_process(COMMAND ${CMD} lqsi --in ${IN} --out ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "walk-plan accepted ${IN} (exit 0); output:\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "walk-plan exit ${rc} but message does not match '${REGEX}':\n${out}${err}")
endif()
message(STATUS "rejected as expected (exit ${rc}): ${err}")
