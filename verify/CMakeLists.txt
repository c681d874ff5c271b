# verify/: independent re-proof of a gain certificate (see README.md in this folder). Links the
# observer's model, dynamics, interval scalar and file formats; never design/.
add_library(wg2_verify STATIC
  interval_linalg.cc
  workspace_tree.cc
  branch_and_bound.cc
  verify_certificate.cc
  report_json.cc)
# wg2_interval brings -frounding-math (observer/math/interval.h); Ceres only for ceres::Jet (headers).
target_link_libraries(wg2_verify
  PUBLIC wg2_observer wg2_interval wg2_io Eigen3::Eigen
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
wg2_target_defaults(wg2_verify)

wg2_add_command(wg2-verify-gains
  SOURCES wg2_verify_gains_main.cc
  LIBS wg2_verify wg2_io CLI11::CLI11)
