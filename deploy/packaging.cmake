# `make package`: a Debian package of the daemon, the CLI, the systemd unit
# and the default configuration (CPack DEB).
include(GNUInstallDirs)
install(TARGETS hyselamd hyselam hyselam-client RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_SOURCE_DIR}/deploy/hyselamd.service DESTINATION lib/systemd/system)
if(TARGET hyselam-xmpp)
  install(TARGETS hyselam-xmpp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${CMAKE_SOURCE_DIR}/deploy/hyselam-xmpp.service DESTINATION lib/systemd/system)
  install(FILES ${CMAKE_SOURCE_DIR}/docs/chat.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
install(FILES ${CMAKE_SOURCE_DIR}/deploy/hyselamd.conf DESTINATION /etc/hyselam)
# The web viewer (hyselamd.conf's http_root points here); its browser test stays out.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/clients/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hyselam/web
        PATTERN test EXCLUDE)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/tokens.example ${CMAKE_SOURCE_DIR}/README.md
              ${CMAKE_SOURCE_DIR}/docs/security.md ${CMAKE_SOURCE_DIR}/docs/cli.md
              ${CMAKE_SOURCE_DIR}/docs/http.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/deploy/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Debian wants the changelog (of a native package) compressed, reproducibly (gzip -n).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/deploy)
execute_process(COMMAND gzip -9 -n -c ${CMAKE_SOURCE_DIR}/deploy/changelog.Debian
                OUTPUT_FILE ${CMAKE_BINARY_DIR}/deploy/changelog.gz)
install(FILES ${CMAKE_BINARY_DIR}/deploy/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hyselam)
set(CPACK_PACKAGE_VENDOR "HySeLAM developers")
set(CPACK_PACKAGE_CONTACT "HySeLAM developers <hyselam@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "semantic-map server for robot fleets")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "hyselamd keeps one shared semantic map of a building for a fleet of robots
and the people who work with them: gridmaps become places, doors and walls,
descriptions in English name the places, robots report where they are.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_SOURCE_DIR}/deploy/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_INSTALL_DIRECTORY hyselam)
set(CPACK_INSTALL_PREFIX /usr)
include(CPack)
