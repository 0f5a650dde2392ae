find_package(OpenSSL REQUIRED)
add_library(hyselam_testing STATIC
  certificates.cc
  crash_cycles.cc
  faulty_store.cc
  process.cc
  synthetic_description.cc
  synthetic_floor.cc
  synthetic_views.cc
  temp_dir.cc
  test_context.cc
)
target_link_libraries(hyselam_testing PUBLIC
  hyselam_core hyselam_proto SQLite::SQLite3 OpenCVParts::OpenCVParts octomap octomath absl::str_format GTest::gtest OpenSSL::Crypto)
target_compile_definitions(hyselam_testing PRIVATE
  HYSELAMD_PATH="$<TARGET_FILE:hyselamd>"
  HYSELAM_CLI_PATH="$<TARGET_FILE:hyselam>")
