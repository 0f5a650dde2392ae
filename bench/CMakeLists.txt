# Benchmarks are programs, not tests: `make bench` builds them; run them by
# hand (docs/benchmarks.md has the commands and the figures).
add_custom_target(benchmarks)


add_library(hyselam_segmentation_metric STATIC segmentation_metric.cc)
target_link_libraries(hyselam_segmentation_metric PUBLIC OpenCVParts::imgcodecs)

add_executable(segmentation EXCLUDE_FROM_ALL segmentation.cc)
target_link_libraries(segmentation PRIVATE hyselam_segmentation_metric)
target_compile_definitions(segmentation PRIVATE HYSELAM_CLI_PATH="$<TARGET_FILE:hyselam>")
set_target_properties(segmentation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(segmentation hyselam)
add_dependencies(benchmarks segmentation)

add_executable(segmentation_view EXCLUDE_FROM_ALL segmentation_view.cc)
target_link_libraries(segmentation_view PRIVATE OpenCVParts::imgcodecs)
set_target_properties(segmentation_view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(benchmarks segmentation_view)

# Benchmarks that drive the real binaries reuse the tests' process helpers.
if(HYSELAM_TESTS)
  # The README's example floor (examples/), made with the tests' generator.
  add_executable(make_example_floor EXCLUDE_FROM_ALL ${CMAKE_SOURCE_DIR}/examples/make_example_floor.cc)
  target_link_libraries(make_example_floor PRIVATE hyselam_testing OpenCVParts::imgcodecs)
  set_target_properties(make_example_floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

  add_library(hyselam_load_common STATIC EXCLUDE_FROM_ALL load_common.cc)
  target_link_libraries(hyselam_load_common PUBLIC hyselam_proto gRPC::grpc++)

  # Makes its TLS certificate with the tests' helper.
  add_executable(load_generator EXCLUDE_FROM_ALL load_generator.cc)
  target_link_libraries(load_generator PRIVATE hyselam_service hyselam_testing hyselam_load_common)
  set_target_properties(load_generator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(benchmarks load_generator)

  add_executable(soak EXCLUDE_FROM_ALL soak.cc)
  target_link_libraries(soak PRIVATE hyselam_testing hyselam_load_common)
  set_target_properties(soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(soak hyselamd)
  add_dependencies(benchmarks soak)

  add_executable(crash_kills EXCLUDE_FROM_ALL crash_kills.cc)
  target_link_libraries(crash_kills PRIVATE hyselam_testing)
  set_target_properties(crash_kills PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(crash_kills hyselamd)
  add_dependencies(benchmarks crash_kills)

  add_executable(query_roundtrip EXCLUDE_FROM_ALL query_roundtrip.cc)
  target_link_libraries(query_roundtrip PRIVATE hyselam_proto)
  set_target_properties(query_roundtrip PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(benchmarks query_roundtrip)

  add_executable(merge_floors EXCLUDE_FROM_ALL merge_floors.cc)
  target_link_libraries(merge_floors PRIVATE hyselam_testing hyselam_proto hyselam_common)
  set_target_properties(merge_floors PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(merge_floors hyselamd hyselam)
  add_dependencies(benchmarks merge_floors)

  add_executable(language_round EXCLUDE_FROM_ALL language_round.cc)
  target_link_libraries(language_round PRIVATE hyselam_testing hyselam_proto hyselam_common)
  set_target_properties(language_round PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(language_round hyselamd hyselam)
  add_dependencies(benchmarks language_round)

  add_executable(merge_generated EXCLUDE_FROM_ALL merge_generated.cc)
  target_link_libraries(merge_generated PRIVATE hyselam_testing hyselam_proto hyselam_common)
  set_target_properties(merge_generated PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(merge_generated hyselamd hyselam)
  add_dependencies(benchmarks merge_generated)
endif()

add_executable(merge_speed EXCLUDE_FROM_ALL merge_speed.cc)
target_link_libraries(merge_speed PRIVATE hyselam_merge)
set_target_properties(merge_speed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(benchmarks merge_speed)

add_executable(parse_facts EXCLUDE_FROM_ALL parse_facts.cc)
target_link_libraries(parse_facts PRIVATE hyselam_language)
set_target_properties(parse_facts PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(benchmarks parse_facts)
# SeLoViS: the filter on COLD's real room sequences (simulated classifier).
add_executable(selovis_cold EXCLUDE_FROM_ALL selovis_cold.cc)
target_link_libraries(selovis_cold PRIVATE hyselam_localization)
set_target_properties(selovis_cold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(benchmarks selovis_cold)

# SeLoViS on synthetic camera sequences: accuracy under another light, and
# descriptor time. They draw the frames with the tests' renderer.
if(HYSELAM_TESTS)
  add_executable(selovis_accuracy EXCLUDE_FROM_ALL selovis_accuracy.cc)
  target_link_libraries(selovis_accuracy PRIVATE hyselam_localization hyselam_testing)
  set_target_properties(selovis_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(benchmarks selovis_accuracy)

  add_executable(selovis_descriptor_speed EXCLUDE_FROM_ALL selovis_descriptor_speed.cc)
  target_link_libraries(selovis_descriptor_speed PRIVATE
    hyselam_localization hyselam_testing OpenCVParts::imgcodecs)
  set_target_properties(selovis_descriptor_speed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(benchmarks selovis_descriptor_speed)

  add_executable(selovis_throughput EXCLUDE_FROM_ALL selovis_throughput.cc)
  target_link_libraries(selovis_throughput PRIVATE
    hyselam_testing hyselam_proto OpenCVParts::imgcodecs)
  set_target_properties(selovis_throughput PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  add_dependencies(selovis_throughput hyselamd hyselam)
  add_dependencies(benchmarks selovis_throughput)
endif()
