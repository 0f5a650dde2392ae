add_library(hyselam_handlers STATIC
  map_handlers.cc
  place_handlers.cc
  robot_handlers.cc
)
target_link_libraries(hyselam_handlers PUBLIC
  hyselam_core hyselam_gr2to hyselam_map absl::str_format)

hyselam_test(handlers_test
  SOURCES handlers_test.cc
  LIBS hyselam_handlers hyselam_testing)
