# Project-wide CMake helpers.

# The folder graph (README.md, "Architecture") and one include root per top-level folder: the build
# tree's include_roots/<folder>/<folder> is a link to the source folder, and a target is given the root
# of its own folder only, so `#include "design/..."` compiles only in a target that links a design/
# library. Together with wg2_check_target_links() (every link checked against the graph at configure
# time) and the ctest tests/layers (every #include of the tree), the README's graph is enforced.
include(${CMAKE_CURRENT_LIST_DIR}/Wg2Layers.cmake)
wg2_read_folder_graph(${PROJECT_SOURCE_DIR}/README.md WG2_LAYER)
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/README.md)
foreach(folder IN LISTS WG2_LAYER_FOLDERS)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${folder})
    file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include_roots/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${PROJECT_BINARY_DIR}/include_roots/${folder}/${folder}
         SYMBOLIC)
  endif()
endforeach()

# Warnings, the folder's include root and its place in the graph, for every target of the project.
function(wg2_target_defaults target)
  file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  wg2_folder_of_path("${relative}/" folder)
  if(NOT folder IN_LIST WG2_LAYER_FOLDERS)
    message(FATAL_ERROR "${target}: folder '${relative}' is not in README.md's folder graph")
  endif()
  set_target_properties(${target} PROPERTIES WG2_FOLDER ${folder})
  set_property(GLOBAL APPEND PROPERTY WG2_TARGETS ${target})
  get_target_property(type ${target} TYPE)
  set(root $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include_roots/${folder}>)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${root})
    return()
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(type STREQUAL "EXECUTABLE")
    target_include_directories(${target} PRIVATE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

# A command-line tool: a thin main over a library call.
function(wg2_add_command name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  wg2_target_defaults(${name})
  # A command's own source declares its options and calls the libraries, where the work is: at -O1
  # it compiles in half the time of -O3 and runs no slower.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()

# Sources and libraries of the one benchmark binary, wg2-bench (tests/bench), which each part of
# the project adds to with wg2_add_benchmark(SOURCES ... LIBS ...).
function(wg2_add_benchmark)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  foreach(src IN LISTS ARG_SOURCES)
    get_filename_component(abs ${src} ABSOLUTE)
    set_property(GLOBAL APPEND PROPERTY WG2_BENCH_SOURCES ${abs})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY WG2_BENCH_LIBS ${ARG_LIBS})
endfunction()

# A GoogleTest binary. Its tests are registered with ctest one by one, except the suites named in
# SUITES: each of those is one ctest (`<name>.<suite>`), run in one process, for suites whose tests
# share a costly in-process cache (the fits' simulated runs); the binary's other tests stay one by
# one (`<name>.others`, all that no SUITES entry matches, so nothing is left out).
#
# UNIT marks a library-level test binary (one that calls the libraries in-process); it is built only
# when WG2_BUILD_UNIT_TESTS is on (the default; CMakeLists.txt). The others drive what ships as built:
# the commands, the C header and interface, the real-time calls' allocation guards.
# NOT_SANITIZED marks a binary of accuracy tests on long simulated runs, built in every build type but
# Asan: under the sanitizers the simulations take 40 times as long (minutes), and the code they feed
# runs there through the commands' tests instead (README "Tests and CI").
function(wg2_add_gtest name)
  cmake_parse_arguments(ARG "UNIT;NOT_SANITIZED" "" "SOURCES;LIBS;LABELS;SUITES" ${ARGN})
  if(ARG_UNIT AND NOT WG2_BUILD_UNIT_TESTS)
    return()
  endif()
  if(ARG_NOT_SANITIZED AND CMAKE_BUILD_TYPE STREQUAL "Asan")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  wg2_target_defaults(${name})
  # The tests' own code at -O1 in Release: the code under test is the libraries', at -O3 (and the
  # templates the tests instantiate compute the same numbers at any level: no fast-math); -O1
  # compiles the test files in 80% of the time of -O3. wg2-bench and the libraries it shares with the
  # tests stay at -O3.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  if(NOT ARG_SUITES)
    gtest_discover_tests(${name}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
      PROPERTIES LABELS "${ARG_LABELS}"
      DISCOVERY_TIMEOUT 60)
    return()
  endif()
  set(named "")
  foreach(suite IN LISTS ARG_SUITES)
    add_test(NAME ${name}.${suite} COMMAND ${name} --gtest_filter=${suite}.*
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name}.${suite} PROPERTIES LABELS "${ARG_LABELS}")
    string(APPEND named ":${suite}.*")
  endforeach()
  string(SUBSTRING "${named}" 1 -1 named)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    TEST_FILTER "-${named}"
    PROPERTIES LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# A libFuzzer target and its bounded ctest run (tests/testing/run_fuzz.cmake): built only where the
# compiler is clang (libFuzzer ships with it; g++ has none), which is the Asan build of bootstrap.sh,
# so the target is also under AddressSanitizer + UndefinedBehaviorSanitizer. `-fsanitize=fuzzer`
# applies to this target alone: it compiles SOURCES, the harness and the code under test, itself, so
# that the parser's branches are instrumented for libFuzzer's coverage feedback (a library of the
# ordinary build is not), and links only LIBS (external libraries). FOLDERS: the source folders the
# sources include from. The run starts from a copy of CORPUS (the source tree is never written),
# with DICT when given, for RUNS inputs from a fixed seed, and fails on any crash, leak, timeout or
# sanitizer report. A count, not a time, so that a slower machine runs as many inputs (a timed run
# reached further on CI than here once, and found an input this machine's had not). The runs are
# close to, not exactly, the same: the coverage of the same inputs varies by a few edges between
# processes, which steers the mutations. Longer campaigns, with other seeds, are for finding inputs
# (README.md, "Tests and CI").
function(wg2_add_fuzz_test name)
  cmake_parse_arguments(ARG "" "CORPUS;DICT;RUNS;MAX_LEN" "SOURCES;LIBS;FOLDERS;LABELS" ${ARGN})
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_BUILD_TYPE STREQUAL "Asan")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  wg2_target_defaults(${name})
  foreach(folder IN LISTS ARG_FOLDERS)
    target_include_directories(${name} PRIVATE ${PROJECT_BINARY_DIR}/include_roots/${folder})
  endforeach()
  # The sources come from several folders, whose anonymous namespaces may share names.
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(NOT ARG_MAX_LEN)
    set(ARG_MAX_LEN 16384)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND}
             -DFUZZER=$<TARGET_FILE:${name}> -DNAME=${name} -DCORPUS=${ARG_CORPUS} -DDICT=${ARG_DICT}
             -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}-run -DRUNS=${ARG_RUNS}
             -DMAX_LEN=${ARG_MAX_LEN}
             -P ${PROJECT_SOURCE_DIR}/tests/testing/run_fuzz.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "fuzz;${ARG_LABELS}" TIMEOUT 300)
endfunction()

# Embeds a text file into a C++ source as a std::string_view constant `symbol` in namespace wg2.
function(wg2_embed_text out_cc symbol input)
  file(READ ${input} WG2_EMBED_TEXT)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${input})
  set(WG2_EMBED_SYMBOL ${symbol})
  configure_file(${PROJECT_SOURCE_DIR}/cmake/embed_text.cc.in ${out_cc} @ONLY)
endfunction()
