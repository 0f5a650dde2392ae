add_executable(hyselam
  cli.cc
  commands_language.cc
  commands_map.cc
  commands_place.cc
  commands_robot.cc
  commands_segment.cc
  format.cc
  main.cc
)
target_link_libraries(hyselam PRIVATE hyselam_proto hyselam_gr2to hyselam_language absl::strings absl::str_format gRPC::grpc++)
