# Installation and the CMake package: `cmake --install` puts the run-time libraries, their headers,
# the commands, the WG2 model and a package config, so that another project does
#   find_package(wg2_ndo 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE wg2_ndo::observer)
# (tests/install builds such a project against the installed tree). Exported targets:
#   wg2_ndo::observer            everything to run the certified observer: core, files, gate, C API
#   wg2_ndo::observer_core       model, templated dynamics, friction, the NDO (Eigen only)
#   wg2_ndo::io                  model YAML, certificate JSON, logs, gain header, model hash, built-in WG2
#   wg2_ndo::verify              the independent verification; wg2_ndo::interval its interval scalar,
#                                wg2_ndo::interval_math the interval matrices and mass-matrix evaluators
#   wg2_ndo::observer_certified  the certificate gate
#   wg2_ndo::c_api               drivers/wg2_ndo.h (extern "C"), static
#   wg2_ndo::ndo_shared          the same as the shared library libwg2_ndo.so (only its C symbols)
#   wg2_ndo::udp                 the UDP bridge's datagrams and protocol (drivers/udp_*.h)
#   wg2_ndo::drivers, ::plot     link-only parts of the C interface (log replay; gnuplot figures)
# Headers keep the repository's layout under include/wg2_ndo (#include "observer/ndo.h"). The Python
# package wg2_ndo goes to WG2_PYTHON_INSTALL_DIR under the prefix, where it finds the shared library
# and the commands by paths relative to itself.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(WG2_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/wg2_ndo)
set(WG2_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/wg2_ndo)
set(WG2_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/wg2_ndo)

# The umbrella target users link.
add_library(wg2_ndo_observer INTERFACE)
target_link_libraries(wg2_ndo_observer INTERFACE wg2_certificate_gate wg2_observer wg2_io wg2_ndo_c)

set(wg2_export_names
  wg2_observer observer_core
  wg2_interval interval
  wg2_interval_math interval_math
  wg2_io io
  wg2_verify verify
  wg2_certificate_gate certificate_gate
  wg2_ndo_c c_api
  wg2_ndo_shared ndo_shared
  wg2_udp udp
  wg2_drivers drivers
  wg2_plot plot
  wg2_ndo_observer observer)
set(wg2_export_targets "")
while(wg2_export_names)
  list(POP_FRONT wg2_export_names target export_name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  # The build tree's include root comes from wg2_target_defaults (BUILD_INTERFACE); this is the
  # installed one.
  target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${WG2_INSTALL_INCLUDEDIR}>)
  list(APPEND wg2_export_targets ${target})
endwhile()

install(TARGETS ${wg2_export_targets}
  EXPORT wg2_ndoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT wg2_ndoTargets NAMESPACE wg2_ndo:: DESTINATION ${WG2_INSTALL_CMAKEDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/observer ${PROJECT_SOURCE_DIR}/verify
        DESTINATION ${WG2_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_SOURCE_DIR}/drivers/udp_datagram.h ${PROJECT_SOURCE_DIR}/drivers/udp_bridge.h
              ${PROJECT_SOURCE_DIR}/drivers/wg2_ndo.h
        DESTINATION ${WG2_INSTALL_INCLUDEDIR}/drivers)

install(TARGETS wg2-model wg2-design-gains wg2-verify-gains wg2-simulate wg2-replay
                wg2-validate-model wg2-identify-friction wg2-identify-inertia wg2-observer-udp
                wg2-udp-soak wg2-tune-bandwidth
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The Python site directory under the prefix: Debian's interpreter reads
# <prefix>/lib/python3.X/dist-packages (for the prefix /usr/local), others site-packages.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import sys, sysconfig; d = 'dist-packages' if 'deb_system' in sysconfig.get_scheme_names() else 'site-packages'; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/{d}')"
  OUTPUT_VARIABLE WG2_PYTHON_SITE_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(WG2_PYTHON_INSTALL_DIR ${WG2_PYTHON_SITE_DEFAULT} CACHE STRING
    "Where cmake --install puts the Python package wg2_ndo, relative to the prefix")
set(WG2_PYTHON_PACKAGE_DIR ${WG2_PYTHON_INSTALL_DIR}/wg2_ndo)
# The installed package's _location.py: the library and the commands relative to the package.
file(RELATIVE_PATH WG2_PY_LIBRARY /prefix/${WG2_PYTHON_PACKAGE_DIR}
     /prefix/${CMAKE_INSTALL_LIBDIR}/libwg2_ndo.so.${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
file(RELATIVE_PATH WG2_PY_BIN_DIR /prefix/${WG2_PYTHON_PACKAGE_DIR} /prefix/${CMAKE_INSTALL_BINDIR})
configure_file(${PROJECT_SOURCE_DIR}/drivers/python/_location.py.in
               ${PROJECT_BINARY_DIR}/python_install/_location.py @ONLY)
list(TRANSFORM WG2_PYTHON_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/drivers/python/wg2_ndo/
     OUTPUT_VARIABLE wg2_python_files)
install(FILES ${wg2_python_files} ${PROJECT_BINARY_DIR}/python_install/_location.py
        DESTINATION ${WG2_PYTHON_PACKAGE_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/examples/wg2/wg2.yaml DESTINATION ${WG2_INSTALL_DATADIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wg2_ndoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/wg2_ndoConfig.cmake
  INSTALL_DESTINATION ${WG2_INSTALL_CMAKEDIR}
  PATH_VARS WG2_INSTALL_INCLUDEDIR WG2_INSTALL_DATADIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/wg2_ndoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/wg2_ndoConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/wg2_ndoConfigVersion.cmake
        DESTINATION ${WG2_INSTALL_CMAKEDIR})
