# The fuzz targets build in both modes (a regression test, or libFuzzer).
add_subdirectory(fuzz)

if(NOT HYSELAM_TESTS)
  return()
endif()

add_subdirectory(testing)

hyselam_test(sqlite_store_test
  SOURCES sqlite_store_test.cc store_suite.cc
  LIBS hyselam_storage hyselam_testing)

hyselam_test(cli_integration_test
  SOURCES integration/cli_test.cc
  LIBS hyselam_testing hyselam_proto)
add_dependencies(cli_integration_test hyselamd hyselam)

hyselam_test(converse_integration_test
  SOURCES integration/converse_test.cc
  LIBS hyselam_testing hyselam_proto)
add_dependencies(converse_integration_test hyselamd hyselam)

hyselam_test(concurrency_test
  SOURCES integration/concurrency_test.cc
  LIBS hyselam_service hyselam_testing)
hyselam_test(selovis_integration_test
  SOURCES integration/selovis_test.cc
  LIBS hyselam_testing hyselam_proto OpenCVParts::imgcodecs)
add_dependencies(selovis_integration_test hyselamd hyselam)

hyselam_test(http_integration_test
  SOURCES integration/http_test.cc
  LIBS hyselam_service hyselam_testing)

# The web viewer in Debian's Chromium (playwright-core from npm, pinned).
add_test(NAME viewer_browser_test
  COMMAND ${CMAKE_SOURCE_DIR}/clients/web/test/run.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(viewer_browser_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)

hyselam_test(crash_integration_test
  SOURCES integration/crash_test.cc
  LIBS hyselam_testing)
add_dependencies(crash_integration_test hyselamd)

hyselam_test(security_integration_test
  SOURCES integration/security_test.cc
  LIBS hyselam_service hyselam_testing)
add_dependencies(security_integration_test hyselamd hyselam)

# deploy/: the systemd unit, the example configuration, the Debian package.
add_test(NAME deploy_check
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/check.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(deploy_check PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

hyselam_test(readme_test
  SOURCES integration/readme_test.cc
  LIBS hyselam_testing OpenCVParts::imgcodecs)
target_compile_definitions(readme_test PRIVATE
  HYSELAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" HYSELAM_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(readme_test hyselamd hyselam make_example_floor)

hyselam_test(options_defaults_test
  SOURCES options_defaults_test.cc
  LIBS hyselam_core hyselam_gr2to hyselam_merge hyselam_localization)
target_compile_definitions(options_defaults_test PRIVATE HYSELAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Lock annotations (ABSL_GUARDED_BY and friends) are promises only when
# checked: GCC ignores them, clang's thread-safety analysis reads them.
add_test(NAME ThreadSafetyAnalysis
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/thread-safety-check.py ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/server/core/map_registry.cc
          ${CMAKE_SOURCE_DIR}/server/core/robot_registry.cc
          ${CMAKE_SOURCE_DIR}/server/core/event_hub.cc
          ${CMAKE_SOURCE_DIR}/server/core/localization_registry.cc
          ${CMAKE_SOURCE_DIR}/server/core/object_dictionary.cc)
