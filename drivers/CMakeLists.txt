# drivers/: what the observer runs on (README.md in this folder): the driver interface, the simulated
# WG2, log replay, the commands wg2-simulate, wg2-replay and wg2-validate-model, the UDP real-time
# bridge and the C interface. Uses observer/ and verify/ (the certificate gate), never design/.

add_library(wg2_drivers STATIC
  robot_driver.cc
  trajectory.cc
  simulated_robot.cc
  log_replay.cc
  observer_loop.cc
  analysis.cc
  model_validation.cc)
target_link_libraries(wg2_drivers PUBLIC wg2_observer wg2_io wg2_plot)
wg2_target_defaults(wg2_drivers)

# The commands' library calls, and the options wg2-simulate and wg2-replay share; they configure
# observers only through the certificate gate.
add_library(wg2_driver_commands STATIC commands.cc observer_command_options.cc)
target_link_libraries(wg2_driver_commands PUBLIC wg2_drivers wg2_certificate_gate wg2_command
  PRIVATE wg2_io)
wg2_target_defaults(wg2_driver_commands)

wg2_add_command(wg2-simulate SOURCES simulate_main.cc LIBS wg2_driver_commands wg2_command)
wg2_add_command(wg2-replay SOURCES replay_main.cc LIBS wg2_driver_commands wg2_command)
wg2_add_command(wg2-validate-model SOURCES validate_model_main.cc LIBS wg2_driver_commands wg2_command)

# The real-time UDP bridge (README.md, "The UDP real-time bridge"): fixed-size datagrams checked by
# zlib's CRC-32, the bridge (peer locking, drop counters, gaps, timeouts, restarts, statistics) and
# wg2-observer-udp; wg2-udp-soak is the 1 kHz loopback soak client (examples/udp), not run by ctest.
add_library(wg2_udp STATIC udp_datagram.cc udp_bridge.cc)
target_link_libraries(wg2_udp PUBLIC wg2_observer PRIVATE ZLIB::ZLIB)
wg2_target_defaults(wg2_udp)
wg2_add_command(wg2-observer-udp SOURCES udp_bridge_main.cc
  LIBS wg2_udp wg2_driver_commands wg2_certificate_gate wg2_io wg2_command)
wg2_add_command(wg2-udp-soak SOURCES udp_soak_main.cc LIBS wg2_udp wg2_drivers wg2_io wg2_command)

# The C interface (wg2_ndo.h, extern "C") for Simulink S-functions, Python ctypes and other
# languages; it configures observers only through the certificate gate, from files or from the data
# of a header written by `wg2-design-gains --emit-header` (observer/io/wg2_gain_data.h).
# Compiled once (wg2_ndo_objects) for the static and the shared library.
add_library(wg2_ndo_objects OBJECT wg2_ndo.cc)
target_link_libraries(wg2_ndo_objects PUBLIC wg2_io PRIVATE wg2_observer wg2_certificate_gate
  wg2_drivers)
wg2_target_defaults(wg2_ndo_objects)
add_library(wg2_ndo_c STATIC $<TARGET_OBJECTS:wg2_ndo_objects>)
target_link_libraries(wg2_ndo_c PUBLIC wg2_io PRIVATE wg2_observer wg2_certificate_gate wg2_drivers)
wg2_target_defaults(wg2_ndo_c)

# The same interface as a shared library, for ctypes (the Python package, drivers/python), dlopen,
# Simulink (examples/simulink) and any other language: libwg2_ndo.so.<major>.<minor> (its SONAME;
# the ABI may change with each minor version before 1.0), exporting only the extern "C" functions
# of wg2_ndo.h (wg2_ndo_exports.map). The static libraries it links are position-independent code
# (CMAKE_POSITION_INDEPENDENT_CODE, CMakeLists.txt).
add_library(wg2_ndo_shared SHARED $<TARGET_OBJECTS:wg2_ndo_objects>)
target_link_libraries(wg2_ndo_shared PRIVATE wg2_io wg2_observer wg2_certificate_gate wg2_drivers)
set_target_properties(wg2_ndo_shared PROPERTIES
  OUTPUT_NAME wg2_ndo
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wg2_ndo_exports.map)
target_link_options(wg2_ndo_shared PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/wg2_ndo_exports.map
  # Sanitized code leaves the sanitizers' symbols to the executable that loads it.
  $<$<NOT:$<CONFIG:Asan>>:-Wl,--no-undefined>)
wg2_target_defaults(wg2_ndo_shared)
set(WG2_NDO_SHARED_FILE
    ${PROJECT_BINARY_DIR}/lib/libwg2_ndo.so.${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    CACHE INTERNAL "The shared library's SONAME file in the build tree")

# The Python package wg2_ndo over the shared library.
add_subdirectory(python)
