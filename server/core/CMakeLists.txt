add_library(hyselam_core STATIC
  event_hub.cc
  localization_registry.cc
  map_registry.cc
  metrics.cc
  object_dictionary.cc
  options.cc
  robot_registry.cc
)
target_link_libraries(hyselam_core PUBLIC
  hyselam_map hyselam_storage hyselam_proto hyselam_common hyselam_localization
  hyselam_objects hyselam_gr2to absl::synchronization)
