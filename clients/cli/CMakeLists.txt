add_executable(hyselam
  cli.cc
  commands_map.cc
  commands_place.cc
  commands_robot.cc
  format.cc
  main.cc
)
target_link_libraries(hyselam PRIVATE hyselam_proto absl::strings absl::str_format gRPC::grpc++)
