# The Python client: stubs generated from proto/ into build/python/hyselam/,
# next to the hand-written package hyselam_client/. Use it with
# PYTHONPATH=build/python /usr/bin/python3 (Debian's python3-grpcio and
# python3-protobuf).
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(NOT GRPC_PYTHON_PLUGIN)
  message(WARNING "grpc_python_plugin not found: the Python client is not built "
                  "(tools/install-deps.sh installs it)")
  return()
endif()

set(PYTHON_OUT ${CMAKE_BINARY_DIR}/python)
set(PROTO_DIR ${CMAKE_SOURCE_DIR}/proto)
# Not grpc/health: a package named "grpc" would hide grpcio.
set(PYTHON_PROTOS ${HYSELAM_API_PROTOS})
set(generated)
set(sources)
foreach(proto ${PYTHON_PROTOS})
  string(REGEX REPLACE "\\.proto$" "" base ${proto})
  list(APPEND generated ${PYTHON_OUT}/${base}_pb2.py ${PYTHON_OUT}/${base}_pb2_grpc.py)
  list(APPEND sources ${PROTO_DIR}/${proto})
endforeach()
add_custom_command(
  OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PYTHON_OUT}
  COMMAND protobuf::protoc -I ${PROTO_DIR} --python_out=${PYTHON_OUT}
          --grpc_python_out=${PYTHON_OUT}
          --plugin=protoc-gen-grpc_python=${GRPC_PYTHON_PLUGIN} ${PYTHON_PROTOS}
  DEPENDS ${sources}
  WORKING_DIRECTORY ${PROTO_DIR}
  COMMENT "Generating the Python stubs")

file(GLOB CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hyselam_client/*.py)
set(copied)
foreach(source ${CLIENT_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(
    OUTPUT ${PYTHON_OUT}/hyselam_client/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${source} ${PYTHON_OUT}/hyselam_client/${name}
    DEPENDS ${source})
  list(APPEND copied ${PYTHON_OUT}/hyselam_client/${name})
endforeach()
add_custom_target(python_client ALL DEPENDS ${generated} ${copied})

if(HYSELAM_TESTS)
  add_test(NAME python_client_test
    COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -v)
  set_tests_properties(python_client_test PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PYTHON_OUT};HYSELAMD=$<TARGET_FILE:hyselamd>;HYSELAM_CLI=$<TARGET_FILE:hyselam>"
    TIMEOUT 300)
endif()
