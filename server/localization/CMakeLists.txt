# SeLoViS: descriptors, the place classifier and the Markov filter. Plain
# C++ on OpenCV (core, imgproc, ml): no gRPC, no SQL.
add_library(hyselam_localization STATIC
  classifier.cc
  descriptor.cc
  options.cc
  place_filter.cc
)
target_link_libraries(hyselam_localization PUBLIC
  hyselam_proto OpenCVParts::ml absl::status absl::statusor absl::strings
  absl::span)

hyselam_test(localization_test
  SOURCES descriptor_test.cc classifier_test.cc place_filter_test.cc
  LIBS hyselam_localization hyselam_testing)
