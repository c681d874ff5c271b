# The Python package wg2_ndo (ctypes over libwg2_ndo.so; numpy when installed). In the build tree it
# is assembled in <build>/python, so that PYTHONPATH=<build>/python imports it with the library and
# commands of this build; cmake --install puts it in the prefix's Python site directory
# (cmake/Wg2Install.cmake, WG2_PYTHON_INSTALL_DIR).
set(WG2_PYTHON_SOURCES __init__.py _arrays.py _capi.py errors.py model.py observer.py)
set(WG2_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python/wg2_ndo)
foreach(source IN LISTS WG2_PYTHON_SOURCES)
  configure_file(wg2_ndo/${source} ${WG2_PYTHON_BUILD_DIR}/${source} COPYONLY)
endforeach()
set(WG2_PY_LIBRARY ${WG2_NDO_SHARED_FILE})
set(WG2_PY_BIN_DIR ${PROJECT_BINARY_DIR}/bin)
configure_file(_location.py.in ${WG2_PYTHON_BUILD_DIR}/_location.py @ONLY)
set(WG2_PYTHON_SOURCES ${WG2_PYTHON_SOURCES} CACHE INTERNAL "The package's files, installed by cmake/Wg2Install.cmake")
