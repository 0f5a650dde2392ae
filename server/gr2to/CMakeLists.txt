add_library(hyselam_gr2to STATIC
  compress.cc
  decode.cc
  delimitation.cc
  doors.cc
  filtering.cc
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
