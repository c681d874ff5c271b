# The installed package used from outside (cmake/Wg2Install.cmake): install this build into a
# fresh prefix and build and run project/ against it (run_install_test.cmake).
add_test(NAME install_outside_project
  COMMAND ${CMAKE_COMMAND}
          -DWG2_BUILD_DIR=${PROJECT_BINARY_DIR}
          -DWG2_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/outside
          -DWG2_PROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
          -DWG2_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DWG2_SANITIZE_FLAGS=${WG2_SANITIZE_FLAGS} ${WG2_SANITIZE_EIGEN}"  # as the project itself
          "-DWG2_SANITIZE_LINK_FLAGS=${WG2_SANITIZE_LINK_FLAGS}"
          -DWG2_C_COMPILER=${CMAKE_C_COMPILER}
          -DWG2_CXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DWG2_PYTHON=${Python3_EXECUTABLE}
          -DWG2_PYTHON_PACKAGE_DIR=${WG2_PYTHON_PACKAGE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install_outside_project PROPERTIES LABELS install TIMEOUT 900)
