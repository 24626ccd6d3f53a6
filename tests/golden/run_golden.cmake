# ctest helper: run one scenario, then compare its trace with the golden file.
# With ROUND_TRIP=1: first print the effective scenario (`uavmpc run CONFIG --print-config`), run
# THAT file and compare its trace with the same golden file. This proves that --print-config loses
# nothing that matters (a key an emitter drops would change the trace), not only that it is
# idempotent.
file(REMOVE ${OUT})
set(scenario ${CONFIG})
if(ROUND_TRIP)
  set(scenario ${OUT}.effective.yaml)
  file(REMOVE ${scenario})
  execute_process(COMMAND ${UAVMPC} run ${CONFIG} --print-config OUTPUT_FILE ${scenario} RESULT_VARIABLE rc
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "uavmpc run ${CONFIG} --print-config exited with ${rc}: ${err}")
  endif()
endif()
execute_process(COMMAND ${UAVMPC} run ${scenario} -o ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "uavmpc run ${scenario} exited with ${rc}: ${err}")
endif()
if(NOT EXISTS ${GOLDEN})
  message(FATAL_ERROR "no golden file ${GOLDEN}; create it with tests/golden/regenerate.sh")
endif()
execute_process(COMMAND ${COMPARE} ${OUT} ${GOLDEN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${scenario}: trace differs from ${GOLDEN}\n${out}${err}")
endif()
