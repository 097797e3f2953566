# The wire and config schema, compiled once into a static library every process links.
set(FISHRL_PROTOS options.proto config.proto wire.proto capture.proto tensorboard.proto)
set(PROTO_SRCS)
set(PROTO_HDRS)
foreach(p ${FISHRL_PROTOS})
  get_filename_component(base ${p} NAME_WE)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/${base}.pb.cc)
  set(hdr ${CMAKE_CURRENT_BINARY_DIR}/${base}.pb.h)
  add_custom_command(
    OUTPUT ${src} ${hdr}
    COMMAND protobuf::protoc --cpp_out=${CMAKE_CURRENT_BINARY_DIR} -I${CMAKE_CURRENT_SOURCE_DIR} -I/usr/include
            ${CMAKE_CURRENT_SOURCE_DIR}/${p}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${p} ${FISHRL_PROTOS}
    COMMENT "protoc ${p}")
  list(APPEND PROTO_SRCS ${src})
  list(APPEND PROTO_HDRS ${hdr})
endforeach()
add_library(fishrl_proto STATIC ${PROTO_SRCS} ${PROTO_HDRS})
target_include_directories(fishrl_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(fishrl_proto PUBLIC protobuf::libprotobuf)
set_target_properties(fishrl_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
