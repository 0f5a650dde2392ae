find_package(OpenSSL REQUIRED)
add_library(hyselam_service STATIC
  auth.cc
  grpc_status.cc
  server.cc
  services.cc
)
target_link_libraries(hyselam_service PUBLIC
  hyselam_handlers hyselam_http hyselam_core hyselam_proto gRPC::grpc++ gRPC::grpc++_reflection OpenSSL::Crypto)

hyselam_test(service_test
  SOURCES auth_test.cc
  LIBS hyselam_service)
