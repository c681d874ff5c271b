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
  SOURCES model_yaml_test.cc urdf_model_test.cc model_hash_test.cc certificate_json_test.cc log_files_test.cc
          plot_test.cc read_text_file_test.cc command_line_test.cc output_files_test.cc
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

# The model loader and the CSV readers under libFuzzer (cmake/Wg2.cmake: clang builds only, i.e. the
# Asan build), each compiling the code it fuzzes; seed corpora and dictionaries in fuzz/.
wg2_add_fuzz_test(observer_model_yaml_fuzz
  SOURCES
    fuzz/model_yaml_fuzz.cc
    ${PROJECT_SOURCE_DIR}/observer/io/model_yaml.cc
    ${PROJECT_SOURCE_DIR}/observer/io/urdf_model.cc
    ${PROJECT_SOURCE_DIR}/observer/io/atomic_file.cc
    ${PROJECT_SOURCE_DIR}/observer/robot_model.cc
    ${PROJECT_SOURCE_DIR}/observer/format.cc
  LIBS Eigen3::Eigen yaml-cpp urdfdom::urdfdom_model
  FOLDERS observer
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/model_corpus
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/model.dict
  RUNS 40000
  LABELS observer)
wg2_add_fuzz_test(observer_urdf_fuzz
  SOURCES
    fuzz/urdf_fuzz.cc
    ${PROJECT_SOURCE_DIR}/observer/io/urdf_model.cc
    ${PROJECT_SOURCE_DIR}/observer/io/model_yaml.cc
    ${PROJECT_SOURCE_DIR}/observer/io/atomic_file.cc
    ${PROJECT_SOURCE_DIR}/observer/robot_model.cc
    ${PROJECT_SOURCE_DIR}/observer/format.cc
  LIBS Eigen3::Eigen yaml-cpp urdfdom::urdfdom_model
  FOLDERS observer
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/urdf_corpus
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/urdf.dict
  RUNS 60000
  LABELS observer)
wg2_add_fuzz_test(observer_log_reader_fuzz
  SOURCES
    fuzz/log_reader_fuzz.cc
    ${PROJECT_SOURCE_DIR}/observer/io/csv.cc
    ${PROJECT_SOURCE_DIR}/observer/io/log_files.cc
    ${PROJECT_SOURCE_DIR}/observer/io/torque_profile.cc
    ${PROJECT_SOURCE_DIR}/observer/io/atomic_file.cc
    ${PROJECT_SOURCE_DIR}/observer/format.cc
  LIBS Eigen3::Eigen
  FOLDERS observer
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/log_corpus
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/log.dict
  RUNS 500000
  LABELS observer)
