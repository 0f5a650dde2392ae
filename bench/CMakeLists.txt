# Benchmarks are programs, not tests: `make bench` builds them; run them by
# hand (docs/benchmarks.md has the commands and the figures).
add_custom_target(benchmarks)

add_executable(load_generator EXCLUDE_FROM_ALL load_generator.cc)
target_link_libraries(load_generator PRIVATE hyselam_service)
set_target_properties(load_generator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_dependencies(benchmarks load_generator)
