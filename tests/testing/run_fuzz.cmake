# ctest driver of a libFuzzer target (wg2_add_fuzz_test, cmake/Wg2.cmake):
#   cmake -DFUZZER=<binary> -DNAME=<name> -DCORPUS=<seed dir> [-DDICT=<dictionary>] -DWORK_DIR=<dir>
#         -DRUNS=<inputs> -DMAX_LEN=<bytes> -P run_fuzz.cmake
# Runs libFuzzer on RUNS inputs (or for 240 s, under ctest's 300 s timeout, on a machine 20 times
# slower than ours), from seed 4, from a copy of the seed corpus (the source tree is never
# written), with the dictionary of the format's keys when given. Fails on any crash, leak, timeout,
# out-of-memory or sanitizer report, showing the end of the run's output, and prints the run's
# executions and coverage.
foreach(var FUZZER NAME CORPUS WORK_DIR RUNS MAX_LEN)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_fuzz.cmake: -D${var}=... is required")
  endif()
endforeach()

set(corpus ${WORK_DIR}/corpus)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${corpus})
file(GLOB seeds ${CORPUS}/*)
file(COPY ${seeds} DESTINATION ${corpus})
set(dict_option "")
if(DEFINED DICT AND NOT DICT STREQUAL "")
  set(dict_option -dict=${DICT})
endif()

execute_process(
  COMMAND ${FUZZER} ${corpus}
          -runs=${RUNS} -max_total_time=240 -seed=4 -reload=0 -max_len=${MAX_LEN} -timeout=10 -rss_limit_mb=2048
          ${dict_option} -print_final_stats=1
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE fuzz_result OUTPUT_VARIABLE fuzz_output ERROR_VARIABLE fuzz_output)
string(REGEX MATCH "Done [0-9]+ runs in [0-9]+ second" done_line "${fuzz_output}")
# The last status line's coverage (the first one is the seed corpus's).
string(REGEX MATCHALL "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" coverage_lines "${fuzz_output}")
list(POP_BACK coverage_lines coverage)
string(REGEX MATCH "stat::number_of_executed_units: [0-9]+" units "${fuzz_output}")
file(GLOB crashes ${WORK_DIR}/crash-* ${WORK_DIR}/leak-* ${WORK_DIR}/timeout-* ${WORK_DIR}/oom-*)
if(NOT fuzz_result EQUAL 0 OR crashes)
  string(LENGTH "${fuzz_output}" length)
  if(length GREATER 6000)
    math(EXPR start "${length} - 6000")
    string(SUBSTRING "${fuzz_output}" ${start} 6000 fuzz_output)
  endif()
  message(FATAL_ERROR "${NAME}: the fuzz run failed (exit ${fuzz_result}; inputs: ${crashes}):\n${fuzz_output}")
endif()
message(STATUS "${NAME}: ${done_line}s; ${units}; ${coverage}")
