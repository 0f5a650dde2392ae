find_package(PNG REQUIRED)

add_library(hyselam_imaging STATIC png_codec.cc)
target_link_libraries(hyselam_imaging PUBLIC
  OpenCVParts::OpenCVParts PNG::PNG absl::status absl::statusor absl::strings)

# Colour PNG/JPEG decoding for SeLoViS: the only library on imgcodecs.
add_library(hyselam_image_decode STATIC image_decode.cc)
target_link_libraries(hyselam_image_decode PUBLIC
  OpenCVParts::imgcodecs absl::status absl::statusor absl::strings)
