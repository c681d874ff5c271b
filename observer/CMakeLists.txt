# observer/: the run-time library (model data, templated dynamics, friction, the NDO; Eigen only,
# real-time safe), the interval scalar shared by design/ and verify/, and the file I/O at the edge.

add_library(wg2_observer STATIC
  robot_model.cc
  model_summary.cc)
target_link_libraries(wg2_observer PUBLIC Eigen3::Eigen)
wg2_target_defaults(wg2_observer)

# Rigorous interval scalar (Boost.Interval with outward-rounded sin/cos). Everything that includes
# observer/math/interval.h must be compiled with -frounding-math, or constant folding at
# round-to-nearest breaks the enclosures: the flag travels with this target.
add_library(wg2_interval INTERFACE)
target_link_libraries(wg2_interval INTERFACE wg2_observer Boost::headers)
target_compile_options(wg2_interval INTERFACE -frounding-math)

# File formats: robot model YAML, model hash, certificate JSON, built-in models.
wg2_embed_text(${PROJECT_BINARY_DIR}/generated/builtin_wg2_model_text.cc kBuiltinWg2ModelYaml
               ${PROJECT_SOURCE_DIR}/examples/wg2/wg2.yaml)
add_library(wg2_io STATIC
  io/model_yaml.cc
  io/model_hash.cc
  io/builtin_models.cc
  io/certificate_json.cc
  io/atomic_file.cc
  ${PROJECT_BINARY_DIR}/generated/builtin_wg2_model_text.cc)
target_link_libraries(wg2_io
  PUBLIC wg2_observer
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json OpenSSL::Crypto)
wg2_target_defaults(wg2_io)

wg2_add_command(wg2-model
  SOURCES wg2_model_main.cc
  LIBS wg2_io CLI11::CLI11 nlohmann_json::nlohmann_json)

# The run-time NDO (paper eqs 3-7, backward Euler; observer/ndo.h): part of the Eigen-only core.
target_sources(wg2_observer PRIVATE ndo.cc)
# CSV tables of numbers (logs, estimates, torque profiles; spec section 8), at the edge.
target_sources(wg2_io PRIVATE io/csv.cc)
# The gate from a certificate to CertifiedGains: the model's SHA-256 and the independent verification.
# Its own target, so that the observer core stays below verify/ in the dependency order.
add_library(wg2_observer_certified STATIC certified_observer.cc)
target_link_libraries(wg2_observer_certified PUBLIC wg2_observer wg2_verify PRIVATE wg2_io)
wg2_target_defaults(wg2_observer_certified)
# The C interface (wg2_ndo.h, extern "C") for Simulink S-functions, Python ctypes and other
# languages; it configures observers only through the certificate gate, from files or from the data
# of a header written by `wg2-design-gains --emit-header` (wg2_gain_data.h).
add_library(wg2_ndo_c STATIC wg2_ndo.cc)
target_link_libraries(wg2_ndo_c PRIVATE wg2_observer wg2_observer_certified wg2_io)
wg2_target_defaults(wg2_ndo_c)
