add_subdirectory(common)
add_subdirectory(map)
add_subdirectory(gr2to)
add_subdirectory(core)
add_subdirectory(handlers)
add_subdirectory(service)

add_executable(hyselamd main.cc)
target_link_libraries(hyselamd PRIVATE hyselam_service)
