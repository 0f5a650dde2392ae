add_library(hyselam_common STATIC
  geometry.cc
  ids.cc
  logging.cc
  text.cc
  time_util.cc
)
target_link_libraries(hyselam_common PUBLIC
  absl::status absl::statusor absl::strings absl::flat_hash_map absl::flat_hash_set
  protobuf::libprotobuf)

hyselam_test(common_test
  SOURCES geometry_test.cc text_test.cc
  LIBS hyselam_common)
