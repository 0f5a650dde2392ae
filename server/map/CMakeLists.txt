add_library(hyselam_map STATIC
  description_merge.cc
  edits.cc
  map_snapshot.cc
  routing.cc
  side_view.cc
  topology_places.cc
  words.cc
)
target_link_libraries(hyselam_map PUBLIC
  hyselam_proto hyselam_common hyselam_storage hyselam_imaging hyselam_merge
  absl::status absl::statusor absl::strings)

hyselam_test(map_test
  SOURCES map_snapshot_test.cc routing_test.cc
  LIBS hyselam_map)
