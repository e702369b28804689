# Runs PROGRAM with ARGS and fails unless it exits with EXPECT and prints exactly one line on
# stderr (the contract for misuse of the command line).
execute_process(COMMAND ${PROGRAM} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: exit code ${rc}, expected ${EXPECT}\n${out}${err}")
endif()
string(STRIP "${err}" err_stripped)
string(FIND "${err_stripped}" "\n" newline)
if(err_stripped STREQUAL "" OR NOT newline EQUAL -1)
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: expected one line on stderr, got:\n${err}")
endif()
