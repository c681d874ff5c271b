# Tests of observer/: the dynamics against KDL and its invariants, the interval scalar, the file
# formats (model YAML, hash, certificate JSON, logs, plots, the outputs' transaction) and their one file
# reader, the commands' options layer, friction, the NDO and its allocation guard.
wg2_add_gtest(observer_dynamics_test
  UNIT
  SOURCES dynamics_kdl_test.cc dynamics_invariants_test.cc dynamics_jet_test.cc
  LIBS wg2_testing)
# Its own binary: tests/testing/allocation_counter.h replaces the allocation functions.
wg2_add_gtest(observer_allocation_test
  SOURCES dynamics_allocation_test.cc
  LIBS wg2_testing wg2_allocation_counter)
wg2_add_gtest(observer_interval_test
  UNIT
  SOURCES interval_test.cc interval_dynamics_test.cc
  LIBS wg2_testing wg2_interval)
wg2_add_gtest(observer_io_test
  UNIT
  SOURCES model_yaml_test.cc model_hash_test.cc certificate_json_test.cc log_files_test.cc plot_test.cc
          read_text_file_test.cc command_line_test.cc output_files_test.cc
  LIBS wg2_testing wg2_plot wg2_drivers wg2_command)
wg2_add_gtest(observer_friction_test
  UNIT
  SOURCES friction_test.cc
  LIBS wg2_testing)
wg2_add_gtest(observer_ndo_test
  UNIT
  SOURCES ndo_test.cc
  LIBS wg2_testing)
# Its own binary: it replaces the allocation functions (as above).
wg2_add_gtest(observer_ndo_allocation_test
  SOURCES ndo_allocation_test.cc
  LIBS wg2_testing wg2_allocation_counter)
