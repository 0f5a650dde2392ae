add_library(hyselam_gr2to STATIC
  compress.cc
  decode.cc
  gridmap_io.cc
  options.cc
)
target_link_libraries(hyselam_gr2to PUBLIC
  hyselam_common hyselam_proto OpenCVParts::OpenCVParts octomap octomath
  Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format)
