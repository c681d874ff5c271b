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
