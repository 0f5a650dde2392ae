add_library(hyselam_merge STATIC topo_merge.cc)
target_link_libraries(hyselam_merge PUBLIC hyselam_proto hyselam_common absl::status absl::statusor)

hyselam_test(merge_test
  SOURCES topo_merge_test.cc
  LIBS hyselam_merge)
