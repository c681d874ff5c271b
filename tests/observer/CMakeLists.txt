wg2_add_gtest(observer_dynamics_test
  SOURCES dynamics_kdl_test.cc dynamics_invariants_test.cc dynamics_jet_test.cc
  LIBS wg2_testing)
wg2_add_gtest(observer_allocation_test
  SOURCES dynamics_allocation_test.cc
  LIBS wg2_testing)
wg2_add_gtest(observer_interval_test
  SOURCES interval_test.cc interval_dynamics_test.cc
  LIBS wg2_testing wg2_interval)
wg2_add_gtest(observer_model_io_test
  SOURCES model_yaml_test.cc model_hash_test.cc certificate_json_test.cc
  LIBS wg2_testing)
wg2_add_gtest(observer_friction_test
  SOURCES friction_test.cc
  LIBS wg2_testing)
# The run-time NDO (observer/ndo.h) and its test-only gains (ndo_test_support).
add_library(wg2_ndo_test_support STATIC ndo_test_support.cc)
target_link_libraries(wg2_ndo_test_support PUBLIC wg2_observer wg2_io)
wg2_target_defaults(wg2_ndo_test_support)
wg2_add_gtest(observer_ndo_test
  SOURCES ndo_test.cc
  LIBS wg2_ndo_test_support wg2_testing)
# Its own binary: it replaces the global operator new to count allocations.
wg2_add_gtest(observer_ndo_allocation_test
  SOURCES ndo_allocation_test.cc
  LIBS wg2_ndo_test_support wg2_testing)
# The certificate gate, with certificates from the design library.
add_library(wg2_designed_certificate STATIC designed_certificate.cc)
target_link_libraries(wg2_designed_certificate PUBLIC wg2_observer wg2_io PRIVATE wg2_design)
wg2_target_defaults(wg2_designed_certificate)
wg2_add_gtest(observer_certified_observer_test
  SOURCES certified_observer_test.cc
  LIBS wg2_observer_certified wg2_designed_certificate wg2_io)
# Gains made at build time by wg2-design-gains, as JSON and as the --emit-header C header, for the
# C interface test (a test written in C) and the header-against-JSON test.
set(WG2_TEST_GAINS_DIR ${CMAKE_CURRENT_BINARY_DIR}/gains)
add_custom_command(
  OUTPUT ${WG2_TEST_GAINS_DIR}/wg2_gains.json ${WG2_TEST_GAINS_DIR}/wg2_gains.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${WG2_TEST_GAINS_DIR}
  COMMAND wg2-design-gains --out ${WG2_TEST_GAINS_DIR}/wg2_gains.json
          --emit-header ${WG2_TEST_GAINS_DIR}/wg2_gains.h
  DEPENDS wg2-design-gains
  COMMENT "Designing the WG2 test gains (certificate JSON and C header)"
  VERBATIM)
add_custom_target(wg2_test_gains DEPENDS ${WG2_TEST_GAINS_DIR}/wg2_gains.json ${WG2_TEST_GAINS_DIR}/wg2_gains.h)
add_executable(observer_c_api_test c_api_test.c)
set_target_properties(observer_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON LINKER_LANGUAGE CXX)
target_link_libraries(observer_c_api_test PRIVATE wg2_ndo_c)
target_include_directories(observer_c_api_test PRIVATE ${WG2_TEST_GAINS_DIR})
target_compile_definitions(observer_c_api_test PRIVATE WG2_TEST_GAINS_JSON="${WG2_TEST_GAINS_DIR}/wg2_gains.json")
wg2_target_defaults(observer_c_api_test)
add_dependencies(observer_c_api_test wg2_test_gains)
add_test(NAME observer_c_api_test COMMAND observer_c_api_test)
wg2_add_gtest(observer_gain_header_test
  SOURCES gain_header_test.cc
  LIBS wg2_ndo_c wg2_gain_header wg2_drivers wg2_io)
target_include_directories(observer_gain_header_test PRIVATE ${WG2_TEST_GAINS_DIR})
target_compile_definitions(observer_gain_header_test PRIVATE WG2_TEST_GAINS_JSON="${WG2_TEST_GAINS_DIR}/wg2_gains.json")
add_dependencies(observer_gain_header_test wg2_test_gains)
