# The installed package from outside (tests/install/CMakeLists.txt runs this with cmake -P):
# `cmake --install` of this build into a fresh prefix, the installed wg2-design-gains makes a
# certificate for the installed WG2 model, and a separate project (project/) configured with only
# CMAKE_PREFIX_PATH=<prefix> finds wg2_ndo, links wg2_ndo::observer (static, C++) and
# wg2_ndo::ndo_shared (the shared library, from C), builds and runs both; the installed Python
# package imports from the prefix alone and runs the observer (not under the sanitizers: Python is
# not sanitized).
# Variables: WG2_BUILD_DIR, WG2_WORK_DIR, WG2_PROJECT_DIR, WG2_BUILD_TYPE, WG2_SANITIZE_FLAGS (compile),
# WG2_SANITIZE_LINK_FLAGS, WG2_C_COMPILER, WG2_CXX_COMPILER (the project's), WG2_PYTHON,
# WG2_PYTHON_PACKAGE_DIR.
cmake_minimum_required(VERSION 3.25)
set(prefix ${WG2_WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WG2_WORK_DIR})
file(MAKE_DIRECTORY ${WG2_WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${WG2_BUILD_DIR} --prefix ${prefix})
foreach(f include/wg2_ndo/drivers/wg2_ndo.h include/wg2_ndo/observer/ndo.h
          include/wg2_ndo/drivers/udp_datagram.h share/wg2_ndo/wg2.yaml
          lib/cmake/wg2_ndo/wg2_ndoConfig.cmake lib/libwg2_ndo.so lib/libwg2_ndo.so.0.1
          ${WG2_PYTHON_PACKAGE_DIR}/__init__.py ${WG2_PYTHON_PACKAGE_DIR}/_location.py
          bin/wg2-model bin/wg2-design-gains bin/wg2-verify-gains bin/wg2-simulate bin/wg2-replay
          bin/wg2-validate-model bin/wg2-identify-friction bin/wg2-identify-inertia
          bin/wg2-observer-udp bin/wg2-udp-soak bin/wg2-tune-bandwidth)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()

# Objects built with the sanitizers need them at link time too.
set(flags "")
if(WG2_BUILD_TYPE STREQUAL "Asan")
  set(flags "-DCMAKE_CXX_FLAGS=${WG2_SANITIZE_FLAGS}" "-DCMAKE_C_FLAGS=${WG2_SANITIZE_FLAGS}"
            "-DCMAKE_EXE_LINKER_FLAGS=${WG2_SANITIZE_LINK_FLAGS}")
endif()
run(${CMAKE_COMMAND} -S ${WG2_PROJECT_DIR} -B ${WG2_WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_C_COMPILER=${WG2_C_COMPILER}
    -DCMAKE_CXX_COMPILER=${WG2_CXX_COMPILER} ${flags})
run(${CMAKE_COMMAND} --build ${WG2_WORK_DIR}/build -j2)
run(${prefix}/bin/wg2-design-gains --model ${prefix}/share/wg2_ndo/wg2.yaml
    --out ${WG2_WORK_DIR}/wg2-gains.json)
run(${WG2_WORK_DIR}/build/outside ${WG2_WORK_DIR}/wg2-gains.json)
message(STATUS "${run_output}")
if(NOT run_output MATCHES "outside project: ok")
  message(FATAL_ERROR "the outside program did not report success: ${run_output}")
endif()

run(${WG2_WORK_DIR}/build/outside_shared ${prefix}/share/wg2_ndo/wg2.yaml ${WG2_WORK_DIR}/wg2-gains.json)
message(STATUS "${run_output}")
if(NOT run_output MATCHES "outside shared: ok")
  message(FATAL_ERROR "the shared-library program did not report success: ${run_output}")
endif()

if(NOT WG2_BUILD_TYPE STREQUAL "Asan")
  # From the prefix alone: the package must load the installed library, not the build tree's.
  run(${CMAKE_COMMAND} -E env --unset=WG2_NDO_LIBRARY --unset=WG2_NDO_BIN_DIR
      PYTHONPATH=${prefix}/${WG2_PYTHON_PACKAGE_DIR}/.. PYTHONDONTWRITEBYTECODE=1
      ${WG2_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/check_python_package.py
      ${prefix} ${prefix}/share/wg2_ndo/wg2.yaml ${WG2_WORK_DIR}/wg2-gains.json)
  message(STATUS "${run_output}")
  if(NOT run_output MATCHES "outside python: ok")
    message(FATAL_ERROR "the installed Python package did not run: ${run_output}")
  endif()
endif()
