# design/: certified workspace bounds and the LMI gain design (README.md).

# Each scalar instantiation of the dynamics in its own translation unit (mass_matrix_eval_*.cc).
add_library(wg2_design STATIC
  interval_linalg.cc
  mass_matrix_eval_double.cc
  mass_matrix_eval_interval.cc
  mass_matrix_eval_jet_interval.cc
  matrix_family.cc
  branch_and_bound.cc
  local_search.cc
  workspace_bounds.cc
  sdp.cc
  gain_design.cc)
# wg2_interval carries -frounding-math to every target that includes observer/math/interval.h
# (design/interval_linalg.h does, publicly).
target_link_libraries(wg2_design
  PUBLIC wg2_observer wg2_interval wg2_io Eigen3::Eigen
  PRIVATE Ceres::ceres PkgConfig::IPOPT)
wg2_target_defaults(wg2_design)

wg2_add_command(wg2-design-gains
  SOURCES design_gains_main.cc
  LIBS wg2_design wg2_io CLI11::CLI11)
add_subdirectory(identification)

# wg2-design-gains --emit-header: the certified gains as a self-contained C header (gain_header.h);
# its types are observer/wg2_gain_data.h, embedded at build time so the two cannot drift apart.
wg2_embed_text(${PROJECT_BINARY_DIR}/generated/gain_data_header_text.cc kGainDataHeaderText
               ${PROJECT_SOURCE_DIR}/observer/wg2_gain_data.h)
add_library(wg2_gain_header STATIC gain_header.cc ${PROJECT_BINARY_DIR}/generated/gain_data_header_text.cc)
target_link_libraries(wg2_gain_header PUBLIC wg2_observer PRIVATE wg2_io)
wg2_target_defaults(wg2_gain_header)
target_link_libraries(wg2-design-gains PRIVATE wg2_gain_header)
