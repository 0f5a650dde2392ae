cmake_minimum_required(VERSION 3.22)
project(hyselam VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

option(HYSELAM_WERROR "Treat warnings as errors (GCC; the fuzz build with clang keeps them warnings)" ON)
option(HYSELAM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(HYSELAM_TESTS "Build the tests" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(HYSELAM_FUZZ)
  # Coverage for libFuzzer and sanitizers in every library the target uses.
  # Undefined behaviour stops the fuzzer like a crash does, rather than a
  # line in its log.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  set(HYSELAM_TESTS OFF)
endif()
if(HYSELAM_WERROR AND NOT HYSELAM_FUZZ)
  add_compile_options(-Werror)
endif()

find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(octomap REQUIRED)
find_package(OpenCVParts REQUIRED)

include_directories(${CMAKE_SOURCE_DIR})

if(HYSELAM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# hyselam_test(NAME SOURCES... LIBS ...): a GoogleTest program whose tests
# ctest runs one by one (so `ctest -j` spreads them over the cores).
function(hyselam_test name)
  if(NOT HYSELAM_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(storage)
add_subdirectory(clients)
add_subdirectory(tests)
add_subdirectory(bench)

include(${CMAKE_SOURCE_DIR}/deploy/packaging.cmake)
