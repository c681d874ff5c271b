# A project outside the WG2 NDO tree, built only against the installed package (tests/install).
cmake_minimum_required(VERSION 3.25)
project(wg2_ndo_outside LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(wg2_ndo 0.1 REQUIRED)

add_executable(outside main.cc)
target_link_libraries(outside PRIVATE wg2_ndo::observer)
target_compile_options(outside PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(outside PRIVATE WG2_NDO_MODEL="${wg2_ndo_WG2_MODEL}")

# The shared library alone, from C: nothing of the C++ libraries is needed at link time.
add_executable(outside_shared shared_main.c)
set_target_properties(outside_shared PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(outside_shared PRIVATE wg2_ndo::ndo_shared m)
target_compile_options(outside_shared PRIVATE -Wall -Wextra -Werror)
