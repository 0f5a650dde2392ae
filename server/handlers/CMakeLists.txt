add_library(hyselam_handlers STATIC
  conversation_handlers.cc
  localization_handlers.cc
  map_handlers.cc
  object_handlers.cc
  place_handlers.cc
  robot_handlers.cc
)
target_link_libraries(hyselam_handlers PUBLIC
  hyselam_core hyselam_gr2to hyselam_map hyselam_language hyselam_merge
  hyselam_objects hyselam_conversation hyselam_localization hyselam_image_decode
  absl::str_format)

hyselam_test(handlers_test
  SOURCES handlers_test.cc
  LIBS hyselam_handlers hyselam_testing)

hyselam_test(fault_injection_test
  SOURCES fault_injection_test.cc
  LIBS hyselam_handlers hyselam_testing)
