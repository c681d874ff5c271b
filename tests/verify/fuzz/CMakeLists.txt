# The certificate-parser fuzz target (libFuzzer), a CMake project of its own: libFuzzer comes with
# clang, and the main build may use g++. run_fuzz.cmake configures it with clang++ and runs it.
# It compiles the parser's sources (observer/io/certificate_json.cc, atomic_file.cc) directly.
cmake_minimum_required(VERSION 3.25)
project(wg2_certificate_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz target needs clang++ (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}")
endif()
set(WG2_SOURCE_DIR "" CACHE PATH "the project's source root")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)

add_executable(wg2_certificate_fuzz
  certificate_parser_fuzz.cc
  ${WG2_SOURCE_DIR}/observer/io/certificate_json.cc
  ${WG2_SOURCE_DIR}/observer/io/atomic_file.cc)
target_include_directories(wg2_certificate_fuzz PRIVATE ${WG2_SOURCE_DIR})
target_link_libraries(wg2_certificate_fuzz PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
set(flags -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined)
target_compile_options(wg2_certificate_fuzz PRIVATE ${flags} -Wall -Wextra)
target_link_options(wg2_certificate_fuzz PRIVATE ${flags})
