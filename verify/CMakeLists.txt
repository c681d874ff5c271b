# verify/: independent re-proof of a gain certificate (see README.md in this folder), and above it the
# certificate gate, the only way to CertifiedGains. Uses observer/ (model, dynamics, interval scalar,
# file formats); never design/ (README.md, "Architecture").
add_library(wg2_verify STATIC
  interval_linalg.cc
  workspace_tree.cc
  branch_and_bound.cc
  verify_certificate.cc
  report_json.cc)
# wg2_interval brings -frounding-math (observer/math/interval.h); Ceres only for ceres::Jet (headers).
target_link_libraries(wg2_verify
  PUBLIC wg2_observer wg2_interval_math wg2_io Eigen3::Eigen
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
wg2_target_defaults(wg2_verify)

# The gate from a certificate to CertifiedGains: the model's SHA-256 and the independent verification.
add_library(wg2_certificate_gate STATIC certificate_gate.cc)
target_link_libraries(wg2_certificate_gate PUBLIC wg2_observer wg2_verify PRIVATE wg2_io)
wg2_target_defaults(wg2_certificate_gate)

wg2_add_command(wg2-verify-gains
  SOURCES wg2_verify_gains_main.cc
  LIBS wg2_verify wg2_io wg2_command)
