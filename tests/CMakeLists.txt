# Tests mirror the source tree; every test is registered with ctest through gtest_discover_tests.
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# Independent oracles, used by tests only.
find_package(orocos_kdl REQUIRED)
find_program(CSDP_EXE csdp REQUIRED)
include(GoogleTest)

# Test-only support: models built in code and the KDL oracle.
add_library(wg2_testing STATIC
  testing/test_models.cc
  testing/kdl_oracle.cc)
target_link_libraries(wg2_testing PUBLIC wg2_io wg2_observer ${orocos_kdl_LIBRARIES})
target_include_directories(wg2_testing SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(wg2_testing PUBLIC WG2_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wg2_target_defaults(wg2_testing)

add_subdirectory(observer)
add_subdirectory(drivers)
add_subdirectory(examples)
add_subdirectory(design)
add_subdirectory(verify)
# The benchmark binary is built in Release only: ctest does not run it, and timings of a sanitized
# build mean nothing.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Asan")
  add_subdirectory(bench)
endif()
add_subdirectory(install)
