# hyselam-xmpp, the chat bridge (libstrophe).
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(STROPHE IMPORTED_TARGET libstrophe)
endif()
if(NOT STROPHE_FOUND)
  message(WARNING "libstrophe not found: hyselam-xmpp is not built "
                  "(tools/install-deps.sh installs libstrophe-dev)")
  return()
endif()

add_library(hyselam_chat STATIC chat.cc)
target_link_libraries(hyselam_chat PUBLIC hyselam_proto absl::strings)

add_executable(hyselam-xmpp main.cc bridge.cc)
target_link_libraries(hyselam-xmpp PRIVATE hyselam_chat hyselam_proto gRPC::grpc++
                      PkgConfig::STROPHE Threads::Threads)

hyselam_test(chat_test
  SOURCES chat_test.cc
  LIBS hyselam_chat)

if(HYSELAM_TESTS)
  # A real Prosody, a real hyselamd, people played by slixmpp clients.
  add_test(NAME xmpp_bridge_test
    COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(xmpp_bridge_test PROPERTIES
    ENVIRONMENT "HYSELAMD=$<TARGET_FILE:hyselamd>;HYSELAM_CLI=$<TARGET_FILE:hyselam>;HYSELAM_XMPP=$<TARGET_FILE:hyselam-xmpp>;EXAMPLES=${CMAKE_SOURCE_DIR}/examples"
    TIMEOUT 300 RUN_SERIAL TRUE)
endif()
