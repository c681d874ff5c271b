# ctest driver of the certificate-parser fuzz test (tests/verify/CMakeLists.txt):
#   cmake -DSOURCE_DIR=<project> -DFUZZ_DIR=<this dir> -DBINARY_DIR=<build dir> -DCLANGXX=<clang++>
#         -DSECONDS=<run time> -P run_fuzz.cmake
# Configures and builds the fuzz target with clang++ in its own build directory, then runs libFuzzer
# for SECONDS seconds from the seed corpus (copied, so the source tree is never written) with a
# dictionary of the format's keys. Fails on any crash, leak, sanitizer report or build error, and
# prints the run's statistics.
foreach(var SOURCE_DIR FUZZ_DIR BINARY_DIR CLANGXX SECONDS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fuzz.cmake: -D${var}=... is required")
  endif()
endforeach()

execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${FUZZ_DIR} -B ${BINARY_DIR} -DCMAKE_CXX_COMPILER=${CLANGXX}
          -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWG2_SOURCE_DIR=${SOURCE_DIR}
  RESULT_VARIABLE configure_result OUTPUT_VARIABLE configure_output ERROR_VARIABLE configure_output)
if(NOT configure_result EQUAL 0)
  message(FATAL_ERROR "configuring the fuzz target failed:\n${configure_output}")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} --build ${BINARY_DIR} -j2
  RESULT_VARIABLE build_result OUTPUT_VARIABLE build_output ERROR_VARIABLE build_output)
if(NOT build_result EQUAL 0)
  message(FATAL_ERROR "building the fuzz target failed:\n${build_output}")
endif()

set(corpus ${BINARY_DIR}/corpus)
file(REMOVE_RECURSE ${corpus})
file(MAKE_DIRECTORY ${corpus})
file(GLOB seeds ${FUZZ_DIR}/corpus/*)
file(COPY ${seeds} DESTINATION ${corpus})

execute_process(
  COMMAND ${BINARY_DIR}/wg2_certificate_fuzz ${corpus}
          -max_total_time=${SECONDS} -seed=4 -max_len=16384 -timeout=10 -rss_limit_mb=2048
          -dict=${FUZZ_DIR}/certificate.dict -print_final_stats=1
  WORKING_DIRECTORY ${BINARY_DIR}
  RESULT_VARIABLE fuzz_result OUTPUT_VARIABLE fuzz_output ERROR_VARIABLE fuzz_output)
string(REGEX MATCH "Done [0-9]+ runs in [0-9]+ second" done_line "${fuzz_output}")
# The last status line's coverage (the first one is the seed corpus's).
string(REGEX MATCHALL "cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*" coverage_lines "${fuzz_output}")
list(POP_BACK coverage_lines coverage)
string(REGEX MATCH "stat::number_of_executed_units: [0-9]+" units "${fuzz_output}")
file(GLOB crashes ${BINARY_DIR}/crash-* ${BINARY_DIR}/leak-* ${BINARY_DIR}/timeout-* ${BINARY_DIR}/oom-*)
if(NOT fuzz_result EQUAL 0 OR crashes)
  string(LENGTH "${fuzz_output}" length)
  if(length GREATER 6000)
    math(EXPR start "${length} - 6000")
    string(SUBSTRING "${fuzz_output}" ${start} 6000 fuzz_output)
  endif()
  message(FATAL_ERROR "the certificate parser fuzz run failed (exit ${fuzz_result}; inputs: ${crashes}):\n${fuzz_output}")
endif()
message(STATUS "certificate parser fuzz: ${done_line}s; ${units}; ${coverage}")
