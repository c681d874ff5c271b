# design/identification/: friction identification from constant-velocity runs (paper section 3.3),
# inertial-parameter identification from exciting runs, model-file update (README.md).
add_library(wg2_identification STATIC
  zero_phase_filter.cc
  log_checks.cc
  friction_points.cc
  friction_fit.cc
  model_update.cc
  inertia_identification.cc
  friction_plot.cc
  identify_commands.cc)
target_link_libraries(wg2_identification
  PUBLIC wg2_observer wg2_io wg2_plot Eigen3::Eigen
  PRIVATE Ceres::ceres yaml-cpp)
wg2_target_defaults(wg2_identification)

wg2_add_command(wg2-identify-friction
  SOURCES identify_friction_main.cc
  LIBS wg2_identification wg2_command)
wg2_add_command(wg2-identify-inertia
  SOURCES identify_inertia_main.cc
  LIBS wg2_identification wg2_command)
