# Tests of design/identification/: friction points and fits from simulated constant-velocity runs,
# inertial identification from exciting runs, the model-file update, the commands.
add_library(wg2_identification_testing STATIC sim_logs.cc)
target_link_libraries(wg2_identification_testing PUBLIC wg2_drivers wg2_io)
wg2_target_defaults(wg2_identification_testing)

# The accuracy of the fits against the simulated plant's true parameters: long simulated runs (a
# minute of 1 kHz samples and more), 5-7 s per suite in Release and minutes under the sanitizers, so
# not in the Asan build, where the same fits run through identification_command_test (every friction
# form, the inertial fit, the model update). The suites whose tests share one process's simulated runs
# run as one ctest each.
wg2_add_gtest(identification_fit_test
  NOT_SANITIZED
  SOURCES friction_identification_test.cc inertia_identification_test.cc
  LIBS wg2_identification wg2_identification_testing wg2_testing
  SUITES FrictionIdentification InertiaIdentification InertiaIdentificationOtherSetup
         InertiaIdentificationArmature)
# The logs inertial identification refuses; the suite shares one short simulated run.
wg2_add_gtest(identification_bad_logs_test
  UNIT
  SOURCES inertia_bad_logs_test.cc
  LIBS wg2_identification wg2_identification_testing wg2_testing
  SUITES InertiaIdentificationBadLogs)
wg2_add_gtest(identification_model_update_test
  UNIT
  SOURCES model_update_test.cc
  LIBS wg2_identification wg2_io)
wg2_add_gtest(identification_command_test
  SOURCES command_test.cc
  LIBS wg2_identification wg2_identification_testing wg2_testing)
# The README's friction recipe runs as written, with the commands' folder first on PATH.
target_compile_definitions(identification_command_test PRIVATE
  WG2_IDENTIFY_FRICTION_EXE="$<TARGET_FILE:wg2-identify-friction>"
  WG2_IDENTIFY_INERTIA_EXE="$<TARGET_FILE:wg2-identify-inertia>"
  WG2_COMMANDS_DIR="$<TARGET_FILE_DIR:wg2-simulate>")
add_dependencies(identification_command_test wg2-identify-friction wg2-identify-inertia wg2-simulate)
