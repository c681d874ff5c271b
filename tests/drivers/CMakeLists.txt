# Tests of drivers/: the simulated WG2, the figures of merit, model validation, the commands' library
# calls (replay against online), the interaction-estimate figures, the UDP bridge and the C interface.
wg2_add_gtest(drivers_test
  UNIT
  SOURCES simulated_robot_test.cc analysis_test.cc model_validation_test.cc
  LIBS wg2_drivers wg2_testing)
# Not UNIT: commands_test.cc runs the built commands (their refusals of outputs that would lose data).
wg2_add_gtest(drivers_commands_test
  SOURCES replay_test.cc commands_test.cc ndof_commands_test.cc
  LIBS wg2_driver_commands wg2_testing)
target_compile_definitions(drivers_commands_test PRIVATE
  WG2_SIMULATE_EXE="$<TARGET_FILE:wg2-simulate>"
  WG2_REPLAY_EXE="$<TARGET_FILE:wg2-replay>"
  WG2_VALIDATE_MODEL_EXE="$<TARGET_FILE:wg2-validate-model>"
  WG2_OBSERVER_UDP_EXE="$<TARGET_FILE:wg2-observer-udp>")
add_dependencies(drivers_commands_test wg2-simulate wg2-replay wg2-validate-model wg2-observer-udp)
wg2_add_gtest(drivers_interaction_test
  UNIT
  SOURCES interaction_test.cc
  LIBS wg2_drivers wg2_certificate_gate wg2_testing)
# The commands end to end: exit codes, refusals, replay of a simulated log to identical estimates.
add_test(NAME drivers_commands_end_to_end
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_exit_codes.sh $<TARGET_FILE_DIR:wg2-simulate>
          ${CMAKE_CURRENT_BINARY_DIR}/commands_end_to_end)
set_tests_properties(drivers_commands_end_to_end PROPERTIES TIMEOUT 600)
# The UDP bridge: the datagram format, the protocol core with a fake clock, and the loopback test
# (100000 simulated states plus injected bad datagrams through a served bridge).
wg2_add_gtest(drivers_udp_test
  UNIT
  SOURCES udp_datagram_test.cc udp_bridge_test.cc
  LIBS wg2_udp wg2_certificate_gate wg2_testing)
wg2_add_gtest(drivers_udp_loopback_test
  UNIT
  SOURCES udp_loopback_test.cc
  LIBS wg2_udp wg2_drivers wg2_certificate_gate wg2_testing Threads::Threads)
# wg2-observer-udp end to end: refusals, a served run fed by wg2-udp-soak and stopped by SIGTERM.
add_test(NAME drivers_udp_command
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/udp_command_test.sh $<TARGET_FILE_DIR:wg2-observer-udp>
          ${CMAKE_CURRENT_BINARY_DIR}/udp_command)
set_tests_properties(drivers_udp_command PROPERTIES TIMEOUT 300)
# Its own binary: tests/testing/allocation_counter.h replaces the allocation functions.
wg2_add_gtest(drivers_udp_allocation_test
  SOURCES udp_allocation_test.cc
  LIBS wg2_udp wg2_certificate_gate wg2_testing wg2_allocation_counter)
# The C interface (a test written in C, with the build's designed gains as JSON and as the
# --emit-header C header) and the header's observer against the JSON one.
add_executable(drivers_c_api_test c_api_test.c)
set_target_properties(drivers_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON LINKER_LANGUAGE CXX)
target_link_libraries(drivers_c_api_test PRIVATE wg2_ndo_c)
target_include_directories(drivers_c_api_test PRIVATE ${WG2_TEST_GAINS_DIR})
target_compile_definitions(drivers_c_api_test PRIVATE WG2_TEST_GAINS_JSON="${WG2_TEST_GAINS_JSON}")
wg2_target_defaults(drivers_c_api_test)
add_dependencies(drivers_c_api_test wg2_test_gains)
add_test(NAME drivers_c_api_test COMMAND drivers_c_api_test)

# The shared library: only the C API exported (nm -D) under its SONAME, loaded with dlopen by a C
# program, and the Python package over it (not in the Asan build: an unsanitized interpreter cannot
# load sanitized code), with numpy and with lists.
add_test(NAME drivers_shared_library_exports
  COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:wg2_ndo_shared>
          -DHEADER=${PROJECT_SOURCE_DIR}/drivers/wg2_ndo.h
          -DSONAME=$<TARGET_SONAME_FILE_NAME:wg2_ndo_shared>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/shared_library_exports.cmake)
add_executable(drivers_c_api_dlopen_test c_api_dlopen_test.c)
set_target_properties(drivers_c_api_dlopen_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  LINKER_LANGUAGE CXX)
target_link_libraries(drivers_c_api_dlopen_test PRIVATE wg2_ndo_c ${CMAKE_DL_LIBS})
wg2_target_defaults(drivers_c_api_dlopen_test)
add_dependencies(drivers_c_api_dlopen_test wg2_ndo_shared wg2_test_gains)
add_test(NAME drivers_c_api_dlopen_test
  COMMAND drivers_c_api_dlopen_test $<TARGET_FILE:wg2_ndo_shared> ${WG2_TEST_GAINS_JSON})
if(NOT CMAKE_BUILD_TYPE STREQUAL "Asan")
  foreach(variant numpy lists)
    set(no_numpy 0)
    if(variant STREQUAL "lists")
      set(no_numpy 1)
    endif()
    add_test(NAME drivers_python_package_${variant}
      COMMAND ${Python3_EXECUTABLE} -m unittest -v test_wg2_ndo
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(drivers_python_package_${variant} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WG2_TEST_GAINS_JSON=${WG2_TEST_GAINS_JSON};WG2_NDO_NO_NUMPY=${no_numpy};PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 300)
  endforeach()
endif()
wg2_add_gtest(drivers_gain_header_test
  SOURCES gain_header_test.cc
  LIBS wg2_ndo_c wg2_drivers wg2_testing)
target_include_directories(drivers_gain_header_test PRIVATE ${WG2_TEST_GAINS_DIR})

# The UDP datagram decoder under libFuzzer (cmake/Wg2.cmake: clang builds only, i.e. the Asan build).
wg2_add_fuzz_test(drivers_udp_datagram_fuzz
  SOURCES
    fuzz/udp_datagram_fuzz.cc
    ${PROJECT_SOURCE_DIR}/drivers/udp_datagram.cc
  LIBS ZLIB::ZLIB
  FOLDERS drivers
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/datagram_corpus
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/datagram.dict
  RUNS 4000000
  MAX_LEN 512
  LABELS drivers)
