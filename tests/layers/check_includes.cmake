# Reads every #include "..." of the source tree and fails on an edge that the folder graph of
# README.md ("Architecture") forbids (cmake/Wg2Layers.cmake reads the graph; the build enforces the
# same graph through include roots and a link check, this test reads the sources themselves).
#
#   cmake -DSOURCE_DIR=<repo> -P check_includes.cmake
#       passes when every include is allowed, else prints each forbidden one as
#       "<file>:<line>: <folder>/ may not include <header> (<folder>/ may use: ...)" and fails.
#   cmake -DSOURCE_DIR=<repo> -DSELF_TEST_DIR=<scratch> -P check_includes.cmake
#       the check must catch a forbidden edge: it copies the README's graph into <scratch>, writes a
#       tree with one allowed and one forbidden include, and passes only when exactly the forbidden
#       one is reported.
cmake_minimum_required(VERSION 3.25)
include(${SOURCE_DIR}/cmake/Wg2Layers.cmake)

# wg2_forbidden_includes(<root> <out> <out_files>): the list of violations of the tree under <root>,
# checked against the graph of <root>/README.md, and the number of source files read.
function(wg2_forbidden_includes root out out_files)
  wg2_read_folder_graph(${root}/README.md graph)
  set(violations "")
  set(patterns "")
  foreach(folder IN LISTS graph_FOLDERS)
    foreach(extension h hpp cc cpp c)
      list(APPEND patterns ${root}/${folder}/*.${extension})
    endforeach()
  endforeach()
  file(GLOB_RECURSE files RELATIVE ${root} LIST_DIRECTORIES false ${patterns})
  list(SORT files)
  foreach(file IN LISTS files)
    wg2_folder_of_path(${file} folder)
    file(READ ${root}/${file} text)
    if(NOT text MATCHES "#[ \t]*include[ \t]*\"")
      continue()
    endif()
    string(REPLACE ";" "," text "${text}")
    string(REPLACE "\n" ";" lines "${text}")
    set(line_number 0)
    foreach(line IN LISTS lines)
      math(EXPR line_number "${line_number} + 1")
      if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\"")
        continue()
      endif()
      set(header ${CMAKE_MATCH_1})
      wg2_folder_of_path(${header} used)
      if(used AND used IN_LIST graph_FOLDERS AND NOT used IN_LIST graph_${folder})
        list(JOIN graph_${folder} "/, " allowed)
        list(APPEND violations
             "${file}:${line_number}: ${folder}/ may not include ${header} (${folder}/ may use: ${allowed}/)")
      endif()
    endforeach()
  endforeach()
  set(${out} "${violations}" PARENT_SCOPE)
  list(LENGTH files count)
  set(${out_files} ${count} PARENT_SCOPE)
endfunction()

if(DEFINED SELF_TEST_DIR)
  file(REMOVE_RECURSE ${SELF_TEST_DIR})
  file(MAKE_DIRECTORY ${SELF_TEST_DIR}/observer ${SELF_TEST_DIR}/verify)
  file(COPY ${SOURCE_DIR}/README.md DESTINATION ${SELF_TEST_DIR})
  file(WRITE ${SELF_TEST_DIR}/observer/core.h "#include <vector>\n#include \"observer/other.h\"\n")
  file(WRITE ${SELF_TEST_DIR}/observer/core.cc
       "#include \"observer/core.h\"\n\n  #  include \"verify/proof.h\"  // upwards: forbidden\n")
  file(WRITE ${SELF_TEST_DIR}/verify/proof.cc "#include \"observer/core.h\"\n")
  wg2_forbidden_includes(${SELF_TEST_DIR} violations files)
  set(expected "observer/core.cc:3: observer/ may not include verify/proof.h (observer/ may use: observer/)")
  if(NOT violations STREQUAL expected)
    message(FATAL_ERROR "the include check missed or misreported a forbidden edge:\n"
                        "  expected: ${expected}\n  got:      ${violations}")
  endif()
  message(STATUS "the include check reports the forbidden edge: ${violations}")
  return()
endif()

wg2_forbidden_includes(${SOURCE_DIR} violations files)
if(violations)
  list(LENGTH violations count)
  list(JOIN violations "\n" text)
  message(FATAL_ERROR "${count} include(s) that README.md's folder graph forbids:\n${text}")
endif()
message(STATUS "every #include of the ${files} source files follows README.md's folder graph")
