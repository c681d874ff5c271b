# Tests of verify/: unit tests of the interval linear algebra and the branch and bound, one test file
# per hypothesis, the mutations, the simulation falsification, the command's exit codes and bad
# inputs, the certificate gate, and a bounded libFuzzer run of the certificate parser.

# Shared by the test binaries below, compiled once.
add_library(wg2_verify_test_support STATIC verify_test_support.cc)
target_link_libraries(wg2_verify_test_support PUBLIC wg2_verify wg2_testing GTest::gtest)
wg2_target_defaults(wg2_verify_test_support)

function(wg2_verify_gtest name)
  wg2_add_gtest(${name} ${ARGN} LABELS verify)
endfunction()

wg2_verify_gtest(verify_unit_test
  UNIT
  SOURCES interval_linalg_test.cc workspace_tree_test.cc branch_and_bound_test.cc
  LIBS wg2_verify_test_support)
# One file per hypothesis (verify/verify_certificate.h).
wg2_verify_gtest(verify_hypothesis_test
  UNIT
  SOURCES
    hypothesis_model_test.cc
    hypothesis_x_invertible_test.cc
    hypothesis_gamma_test.cc
    hypothesis_zeta_test.cc
    hypothesis_mass_bounds_test.cc
    hypothesis_lmi_test.cc
    hypothesis_eq8_test.cc
    hypothesis_bandwidth_test.cc
    hypothesis_alpha_test.cc
    hypothesis_ultimate_bound_test.cc
    hypothesis_discrete_test.cc
  LIBS wg2_verify_test_support)
wg2_verify_gtest(verify_mutation_test
  UNIT
  SOURCES mutation_test.cc
  LIBS wg2_verify_test_support)
wg2_verify_gtest(verify_simulation_test
  UNIT
  SOURCES simulation_test.cc
  LIBS wg2_verify_test_support)
# The gate from a certificate to CertifiedGains, with the build's designed certificate.
wg2_verify_gtest(verify_certificate_gate_test
  UNIT
  SOURCES certificate_gate_test.cc
  LIBS wg2_certificate_gate wg2_testing)
wg2_verify_gtest(verify_command_test
  SOURCES command_test.cc
  LIBS wg2_verify_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(verify_command_test PRIVATE
  WG2_VERIFY_GAINS_EXE="$<TARGET_FILE:wg2-verify-gains>")
add_dependencies(verify_command_test wg2-verify-gains)

# The certificate parser under libFuzzer (cmake/Wg2.cmake: clang builds only, i.e. the Asan build),
# as the model, log and datagram decoders are (tests/observer, tests/drivers). The fuzz runs share
# CI's budget (README "Tests and CI"): about a minute in all, in parallel with the other tests.
wg2_add_fuzz_test(verify_certificate_parser_fuzz
  SOURCES
    fuzz/certificate_parser_fuzz.cc
    ${PROJECT_SOURCE_DIR}/observer/io/certificate_json.cc
    ${PROJECT_SOURCE_DIR}/observer/io/atomic_file.cc
  LIBS Eigen3::Eigen nlohmann_json::nlohmann_json
  FOLDERS observer
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus
  DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/certificate.dict
  RUNS 160000
  LABELS verify)

# The PUMA 560's direct-form certificate (tests/verify/data/puma560-direct-gains.json, made by
# wg2-design-gains; see the test's file comment) checked against KDL, and three mutations refused:
# not a UNIT test, so that it runs in the Release build, and NOT_SANITIZED (about 10 s on 2 threads in
# Release, far longer under the sanitizers).
wg2_verify_gtest(verify_puma560_certificate_test
  NOT_SANITIZED
  SOURCES puma560_certificate_test.cc
  LIBS wg2_verify_test_support)
if(TARGET verify_puma560_certificate_test)  # not in the Asan build
  target_compile_definitions(verify_puma560_certificate_test PRIVATE
    WG2_PUMA560_YAML="${PROJECT_SOURCE_DIR}/examples/puma560/puma560.yaml"
    WG2_PUMA560_DIRECT_GAINS_JSON="${CMAKE_CURRENT_SOURCE_DIR}/data/puma560-direct-gains.json")
endif()
