# The public API (hyselam.v1), the options (hyselam.config) and the standard
# health protocol, compiled into one library.
# The project's own protos (the Python client generates these too).
set(HYSELAM_API_PROTOS
  hyselam/v1/geometry.proto
  hyselam/v1/semantic_map.proto
  hyselam/v1/language.proto
  hyselam/v1/map_service.proto
  hyselam/v1/place_service.proto
  hyselam/v1/conversation_service.proto
  hyselam/v1/robot_service.proto
  hyselam/v1/object_service.proto
  hyselam/v1/localization_service.proto
  hyselam/config/options.proto
  CACHE INTERNAL "the .proto files of hyselam.v1 and hyselam.config")
set(HYSELAM_PROTOS ${HYSELAM_API_PROTOS} grpc/health/v1/health.proto)

add_library(hyselam_proto STATIC ${HYSELAM_PROTOS})
target_link_libraries(hyselam_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(hyselam_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

protobuf_generate(
  TARGET hyselam_proto
  LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

get_target_property(GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
protobuf_generate(
  TARGET hyselam_proto
  LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=${GRPC_CPP_PLUGIN}"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
