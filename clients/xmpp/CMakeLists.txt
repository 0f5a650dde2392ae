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
