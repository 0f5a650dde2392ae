# Two binaries: hyselam-client holds every command; hyselam runs the
# offline ones (segment, parse) itself, without loading gRPC, and hands
# everything else to hyselam-client.
add_library(hyselam_cli_base STATIC cli.cc format.cc)
target_link_libraries(hyselam_cli_base PUBLIC hyselam_proto absl::strings absl::str_format)

set(HYSELAM_OFFLINE_COMMANDS commands_language.cc commands_segment.cc)
set(HYSELAM_REMOTE_COMMANDS commands_conversation.cc commands_localization.cc commands_map.cc commands_object.cc commands_watch.cc commands_place.cc commands_robot.cc remote.cc)

add_executable(hyselam-client main.cc ${HYSELAM_OFFLINE_COMMANDS} ${HYSELAM_REMOTE_COMMANDS})
target_link_libraries(hyselam-client PRIVATE
  hyselam_cli_base hyselam_gr2to hyselam_language gRPC::grpc++)

add_executable(hyselam main.cc ${HYSELAM_OFFLINE_COMMANDS})
target_compile_definitions(hyselam PRIVATE HYSELAM_OFFLINE_ONLY)
target_link_libraries(hyselam PRIVATE hyselam_cli_base hyselam_gr2to hyselam_language)
add_dependencies(hyselam hyselam-client)
