# Tests of design/: bounds, SDP (against csdp), certification, the wg2-design-gains command.
#
# The unit tests of design/'s numerics (bounds, SDP, the design's figures) and of the Ceres fits
# (design/identification) are built in the Release build only: they are the slowest to compile and
# to run under the sanitizers, and what they check is re-proven independently by verify/ (sanitized).
# design/ still runs end to end under AddressSanitizer + UndefinedBehaviorSanitizer: the sanitized
# wg2-design-gains makes the test gains at build time (tests/CMakeLists.txt), and the command tests
# run it and the identification commands on simulated logs (README.md, "Tests and CI").
if(NOT CMAKE_BUILD_TYPE STREQUAL "Asan")
  add_library(wg2_design_testing STATIC csdp_oracle.cc)
  target_link_libraries(wg2_design_testing PUBLIC wg2_design wg2_testing GTest::gtest)
  target_compile_definitions(wg2_design_testing PUBLIC WG2_CSDP_EXE="${CSDP_EXE}")
  wg2_target_defaults(wg2_design_testing)

  wg2_add_gtest(design_bounds_test
    SOURCES interval_linalg_test.cc bounds_test.cc
    LIBS wg2_design_testing)
  wg2_add_gtest(design_sdp_test
    SOURCES sdp_test.cc design_test.cc
    LIBS wg2_design_testing)
endif()
wg2_add_gtest(design_command_test
  SOURCES command_test.cc
  LIBS wg2_testing)
target_compile_definitions(design_command_test PRIVATE
  WG2_DESIGN_GAINS_EXE="$<TARGET_FILE:wg2-design-gains>")
add_dependencies(design_command_test wg2-design-gains)
add_subdirectory(identification)
