# SPDX-License-Identifier: GPL-3.0-or-later
# proto: the service contract and its generated code, nothing else.
set(proto_names common store shapes distances correspondences analysis blends query_service)
set(proto_files)
foreach(name ${proto_names})
  list(APPEND proto_files ${CMAKE_CURRENT_SOURCE_DIR}/topomorph/v1/${name}.proto)
endforeach()
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})
get_target_property(grpc_cpp_plugin gRPC::grpc_cpp_plugin LOCATION)

set(generated_sources)
foreach(proto ${proto_files})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${proto})
  string(REGEX REPLACE "\\.proto$" "" stem ${rel})
  set(outputs
    ${generated_dir}/${stem}.pb.cc ${generated_dir}/${stem}.pb.h
    ${generated_dir}/${stem}.grpc.pb.cc ${generated_dir}/${stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${Protobuf_PROTOC_EXECUTABLE}
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${generated_dir}
      --grpc_out=${generated_dir}
      --plugin=protoc-gen-grpc=${grpc_cpp_plugin}
      ${proto}
    DEPENDS ${proto_files}
    COMMENT "protoc ${rel}")
  list(APPEND generated_sources ${outputs})
endforeach()

add_library(topomorph_proto STATIC ${generated_sources})
add_library(topomorph::proto ALIAS topomorph_proto)
target_include_directories(topomorph_proto SYSTEM PUBLIC ${generated_dir})
target_link_libraries(topomorph_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
