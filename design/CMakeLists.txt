# design/: certified workspace bounds and the LMI gain design (README.md).

add_library(wg2_design STATIC
  interval_linalg.cc
  matrix_family.cc
  branch_and_bound.cc
  local_search.cc
  box_samples.cc
  workspace_bounds.cc
  sdp.cc
  gain_design.cc
  ceres_logging.cc)
# wg2_interval_math (observer/) carries -frounding-math to every target that includes
# observer/math/interval.h (design/interval_linalg.h does, publicly).
target_link_libraries(wg2_design
  PUBLIC wg2_observer wg2_interval_math wg2_io Eigen3::Eigen
  PRIVATE Ceres::ceres PkgConfig::IPOPT)
wg2_target_defaults(wg2_design)

# The design through the drivers' gate, with the figures verify proves (design/gated_design.h), and
# the choice of the caps from recordings (design/bandwidth_tuning.h).
add_library(wg2_gated_design STATIC gated_design.cc bandwidth_tuning.cc)
target_link_libraries(wg2_gated_design PUBLIC wg2_design wg2_certificate_gate wg2_verify wg2_plot)
wg2_target_defaults(wg2_gated_design)

# --emit-header writes the C gain header of observer/io/gain_header.h.
wg2_add_command(wg2-design-gains
  SOURCES design_gains_main.cc
  LIBS wg2_gated_design wg2_io wg2_command)
# Which omega_max to pick, from recordings (design/bandwidth_tuning.h).
wg2_add_command(wg2-tune-bandwidth
  SOURCES tune_bandwidth_main.cc
  LIBS wg2_gated_design wg2_plot wg2_io wg2_command)
add_subdirectory(identification)

