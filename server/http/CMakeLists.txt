find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Where hyselamd finds the web viewer when --http-root is not given: the
# source tree's copy by default; packages set the installed folder.
set(HYSELAM_WEB_ROOT "${CMAKE_SOURCE_DIR}/clients/web" CACHE PATH
    "the web viewer's folder, as hyselamd serves it by default")

add_library(hyselam_http STATIC http_gateway.cc)
target_compile_definitions(hyselam_http PRIVATE HYSELAM_WEB_ROOT="${HYSELAM_WEB_ROOT}")
target_link_libraries(hyselam_http PUBLIC hyselam_handlers hyselam_core PkgConfig::HTTPLIB)
