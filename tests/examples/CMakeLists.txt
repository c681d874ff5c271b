# End-to-end runs of the examples (examples/*/run.sh) with this build's commands: each must write its
# PNG and figures within sane bounds (check_example.sh). The asserting figures of the issue are in
# tests/drivers (drivers_interaction_test); these show that the examples work as documented.
set(example_check ${CMAKE_CURRENT_SOURCE_DIR}/check_example.sh)
set(example_bin $<TARGET_FILE_DIR:wg2-simulate>)
add_test(NAME example_fig5
  COMMAND ${example_check} ${PROJECT_SOURCE_DIR}/examples/fig5 ${example_bin}
          ${CMAKE_CURRENT_BINARY_DIR}/fig5 fig5.png model_simplified 12 model_original 25)
add_test(NAME example_fig6
  COMMAND ${example_check} ${PROJECT_SOURCE_DIR}/examples/fig6 ${example_bin}
          ${CMAKE_CURRENT_BINARY_DIR}/fig6 fig6.png friction 30 friction_truth 20)
add_test(NAME example_interaction
  COMMAND ${example_check} ${PROJECT_SOURCE_DIR}/examples/interaction ${example_bin}
          ${CMAKE_CURRENT_BINARY_DIR}/interaction interaction.png interaction 12 rise 0.05 0.2)
set_tests_properties(example_fig5 example_fig6 example_interaction PROPERTIES LABELS example TIMEOUT 600)

# The Python example (examples/python) without its plot: the package over this build's shared
# library and commands, with a bound on the interaction estimate's error (not under the sanitizers).
if(NOT CMAKE_BUILD_TYPE STREQUAL "Asan")
  add_test(NAME example_python
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/design_simulate_replay.py
            ${CMAKE_CURRENT_BINARY_DIR}/python --no-plot --check 15)
  set_tests_properties(example_python PROPERTIES LABELS example TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endif()
