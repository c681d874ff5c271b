# Tests of design/: bounds, SDP (against csdp), certification, the wg2-design-gains command.
add_library(wg2_design_testing STATIC csdp_oracle.cc)
target_link_libraries(wg2_design_testing PUBLIC wg2_design wg2_testing GTest::gtest)
target_compile_definitions(wg2_design_testing PUBLIC WG2_CSDP_EXE="${CSDP_EXE}")
wg2_target_defaults(wg2_design_testing)

wg2_add_gtest(design_numerics_test
  UNIT
  SOURCES interval_linalg_test.cc bounds_test.cc sdp_test.cc design_test.cc
  LIBS wg2_design_testing)
# BandwidthTuningTest's tests share one evaluated grid of caps (designs, gates, replays): one ctest.
wg2_add_gtest(design_command_test
  SOURCES command_test.cc bandwidth_tuning_test.cc
  LIBS wg2_testing wg2_gated_design wg2_drivers
  SUITES BandwidthTuningTest)
target_compile_definitions(design_command_test PRIVATE
  WG2_DESIGN_GAINS_EXE="$<TARGET_FILE:wg2-design-gains>"
  WG2_TUNE_BANDWIDTH_EXE="$<TARGET_FILE:wg2-tune-bandwidth>")
add_dependencies(design_command_test wg2-design-gains wg2-tune-bandwidth)
# A 3-DOF arm designed and gated in both forms (about 25 s each in Release, minutes under ASan).
wg2_add_gtest(design_arm_test
  NOT_SANITIZED
  SOURCES arm_design_test.cc
  LIBS wg2_testing wg2_gated_design)
# The PUMA 560's certified bounds within 1% (about a minute on 2 threads in Release).
wg2_add_gtest(design_puma_bounds_test
  NOT_SANITIZED
  SOURCES puma_bounds_test.cc
  LIBS wg2_testing wg2_design)
# The PUMA 560 designed in the direct form and gated (about 80 s on 2 threads in Release).
wg2_add_gtest(design_puma_design_test
  NOT_SANITIZED
  SOURCES puma_design_test.cc
  LIBS wg2_testing wg2_gated_design)
add_subdirectory(identification)
