# Fuzz targets: plain functions in a library, so that the normal build's
# regression test runs them over the seeds and every crash found, and, with
# HYSELAM_FUZZ (`make fuzz`, clang), one libFuzzer program per target.
if(NOT HYSELAM_TESTS AND NOT HYSELAM_FUZZ)
  return()
endif()
add_library(hyselam_fuzz_targets STATIC
  fuzz_config_files.cc
  fuzz_converse.cc
  fuzz_images.cc
  fuzz_language.cc
)
target_link_libraries(hyselam_fuzz_targets PUBLIC
  hyselam_service hyselam_handlers hyselam_storage hyselam_language
  hyselam_localization hyselam_image_decode hyselam_gr2to absl::strings)

if(HYSELAM_FUZZ)
  add_custom_target(fuzzers)
  add_dependencies(fuzzers fuzz_map_decoders)
  foreach(target IN ITEMS language converse images config_files)
    string(REPLACE "_" ";" words ${target})
    set(function "Fuzz")
    foreach(word IN LISTS words)
      string(SUBSTRING ${word} 0 1 first)
      string(TOUPPER ${first} first)
      string(SUBSTRING ${word} 1 -1 rest)
      string(APPEND function ${first}${rest})
    endforeach()
    add_executable(fuzz_${target} fuzz_entry.cc)
    target_compile_definitions(fuzz_${target} PRIVATE HYSELAM_FUZZ_FUNCTION=${function})
    target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${target} PRIVATE hyselam_fuzz_targets)
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_dependencies(fuzzers fuzz_${target})
  endforeach()
endif()

if(HYSELAM_TESTS)
  hyselam_test(fuzz_regression_test
    SOURCES fuzz_regression_test.cc
    LIBS hyselam_fuzz_targets)
  target_compile_definitions(fuzz_regression_test PRIVATE
    HYSELAM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
endif()
