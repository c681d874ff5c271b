# Tests of drivers/: the CSV files, the simulated WG2, the figures of merit, plots, model validation,
# the commands' library calls (replay against online), and the interaction-estimate figures.
wg2_add_gtest(drivers_test
  SOURCES log_files_test.cc simulated_robot_test.cc analysis_test.cc plot_test.cc model_validation_test.cc
  LIBS wg2_drivers wg2_testing)
wg2_add_gtest(drivers_commands_test
  SOURCES replay_test.cc
  LIBS wg2_driver_commands wg2_designed_certificate wg2_io)
wg2_add_gtest(drivers_interaction_test
  SOURCES interaction_test.cc
  LIBS wg2_drivers wg2_observer_certified wg2_designed_certificate wg2_io)
# The commands end to end: exit codes, refusals, replay of a simulated log to identical estimates.
add_test(NAME drivers_commands_end_to_end
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/command_exit_codes.sh $<TARGET_FILE_DIR:wg2-simulate>
          ${CMAKE_CURRENT_BINARY_DIR}/commands_end_to_end)
set_tests_properties(drivers_commands_end_to_end PROPERTIES TIMEOUT 600)
# The UDP bridge: the datagram format, the protocol core with a fake clock, and the loopback test
# (100000 simulated states plus injected bad datagrams through a served bridge).
wg2_add_gtest(drivers_udp_test
  SOURCES udp_datagram_test.cc udp_bridge_test.cc
  LIBS wg2_udp wg2_observer_certified wg2_designed_certificate wg2_io)
wg2_add_gtest(drivers_udp_loopback_test
  SOURCES udp_loopback_test.cc
  LIBS wg2_udp wg2_drivers wg2_observer_certified wg2_designed_certificate wg2_io Threads::Threads)
# wg2-observer-udp end to end: refusals, a served run fed by wg2-udp-soak and stopped by SIGTERM.
add_test(NAME drivers_udp_command
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/udp_command_test.sh $<TARGET_FILE_DIR:wg2-observer-udp>
          ${CMAKE_CURRENT_BINARY_DIR}/udp_command)
set_tests_properties(drivers_udp_command PROPERTIES TIMEOUT 300)
# Its own binary: it replaces the global operator new to count allocations on the datagram path.
wg2_add_gtest(drivers_udp_allocation_test
  SOURCES udp_allocation_test.cc
  LIBS wg2_udp wg2_observer_certified wg2_designed_certificate wg2_io)
