find_package(PNG REQUIRED)

add_library(hyselam_imaging STATIC png_codec.cc)
target_link_libraries(hyselam_imaging PUBLIC
  OpenCVParts::OpenCVParts PNG::PNG absl::status absl::statusor absl::strings)
