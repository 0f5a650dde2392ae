add_library(hyselam_gr2to STATIC
  compress.cc
  decode.cc
  delimitation.cc
  doors.cc
  filtering.cc
  fuzz_map_decoders.cc
  glass_wall.cc
  gridmap_io.cc
  openings.cc
  options.cc
  render.cc
  segmentation.cc
  to_proto.cc
  voronoi.cc
)
target_link_libraries(hyselam_gr2to PUBLIC
  hyselam_common hyselam_proto hyselam_imaging OpenCVParts::OpenCVParts octomap octomath
  Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format)

hyselam_test(gr2to_test
  SOURCES gr2to_test.cc gridmap_io_test.cc
  LIBS hyselam_gr2to hyselam_testing)

# `make fuzz`: the decoders under libFuzzer (clang only).
if(HYSELAM_FUZZ)
  add_executable(fuzz_map_decoders fuzz_map_decoders.cc)
  target_compile_definitions(fuzz_map_decoders PRIVATE HYSELAM_LIBFUZZER)
  target_compile_options(fuzz_map_decoders PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_map_decoders PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_map_decoders PRIVATE hyselam_gr2to)
  set_target_properties(fuzz_map_decoders PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endif()
