add_library(hyselam_objects STATIC object_map.cc)
target_link_libraries(hyselam_objects PUBLIC
  hyselam_proto hyselam_common hyselam_map absl::status absl::statusor absl::strings)

hyselam_test(objects_test
  SOURCES object_map_test.cc
  LIBS hyselam_objects hyselam_language)
