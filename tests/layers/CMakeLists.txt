# The folder graph of README.md ("Architecture"), read from the sources: every #include of the tree
# must follow it, and the check must catch a forbidden edge in a tree made for that purpose.
add_test(NAME layers.includes_follow_the_folder_graph
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME layers.check_catches_a_forbidden_include
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DSELF_TEST_DIR=${CMAKE_CURRENT_BINARY_DIR}/self_test -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
set_tests_properties(layers.includes_follow_the_folder_graph layers.check_catches_a_forbidden_include
  PROPERTIES LABELS layers)
