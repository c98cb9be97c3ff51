# net: SSL wire formats (protobuf, generated from proto/ at the repository root), UDP, the
# simulator server, the vision client with its tracker, SSL log files. Generated protobuf types
# stay inside this library: its public headers speak sslrl's own types only.
find_package(Protobuf REQUIRED)
find_package(ZLIB REQUIRED)  # gzip-compressed SSL logs

set(SSLRL_PROTO_FILES
  ssl_vision_detection.proto ssl_vision_geometry.proto ssl_vision_wrapper.proto
  ssl_vision_detection_tracked.proto ssl_vision_wrapper_tracked.proto
  ssl_gc_common.proto ssl_gc_geometry.proto ssl_gc_game_event.proto ssl_gc_referee_message.proto
  ssl_simulation_error.proto ssl_simulation_robot_control.proto ssl_simulation_robot_feedback.proto
  ssl_simulation_config.proto ssl_simulation_control.proto
  ssl_simulation_custom_erforce_robot_spec.proto ssl_simulation_custom_erforce_realism.proto
  grsim_packet.proto)
list(TRANSFORM SSLRL_PROTO_FILES PREPEND ${PROJECT_SOURCE_DIR}/proto/)

# protoc runs once per file with proto/ as its import root, so the generated names are flat
# (ssl_vision_wrapper.pb.h). The generated code is compiled without sslrl's warning flags (it is
# not ours to fix) and its headers are SYSTEM includes, so -Werror never sees them.
set(SSLRL_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated/proto)
file(MAKE_DIRECTORY ${SSLRL_PROTO_OUT})
set(SSLRL_PROTO_SOURCES)
foreach(proto_file ${SSLRL_PROTO_FILES})
  get_filename_component(proto_name ${proto_file} NAME_WE)
  set(proto_cc ${SSLRL_PROTO_OUT}/${proto_name}.pb.cc)
  set(proto_h ${SSLRL_PROTO_OUT}/${proto_name}.pb.h)
  add_custom_command(OUTPUT ${proto_cc} ${proto_h}
    COMMAND protobuf::protoc --cpp_out=${SSLRL_PROTO_OUT} -I${PROJECT_SOURCE_DIR}/proto -I${Protobuf_INCLUDE_DIRS} ${proto_file}
    DEPENDS ${proto_file} ${SSLRL_PROTO_FILES} protobuf::protoc
    COMMENT "protoc ${proto_name}.proto"
    VERBATIM)
  list(APPEND SSLRL_PROTO_SOURCES ${proto_cc})
endforeach()
add_library(sslrl_net_proto STATIC ${SSLRL_PROTO_SOURCES})
target_include_directories(sslrl_net_proto SYSTEM PUBLIC ${SSLRL_PROTO_OUT} ${Protobuf_INCLUDE_DIRS})
target_link_libraries(sslrl_net_proto PUBLIC protobuf::libprotobuf)
# Never in a unity build: every generated file defines the same file-local tables.
set_target_properties(sslrl_net_proto PROPERTIES POSITION_INDEPENDENT_CODE ON UNITY_BUILD OFF)
if(SSLRL_SANITIZE)
  target_compile_options(sslrl_net_proto PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
endif()
# The generated code at -O1 in the Release build: its 17 files, compiled one by one, took 66 s of
# CPU at -O3 and compile in about 0.7x the time; encoding and decoding a vision frame stay within
# 5 % (BM_VisionFrame*, docs/performance.md, "Building and testing").
target_compile_options(sslrl_net_proto PRIVATE $<$<CONFIG:Release>:-O1>)

add_library(sslrl_net
  bridge.cpp
  convert.cpp
  codec.cpp
  udp.cpp
  ssl_log.cpp
  referee.cpp
  sim_server.cpp
  client.cpp)
add_library(sslrl::net ALIAS sslrl_net)
target_include_directories(sslrl_net PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Private: the generated types never reach a target that links sslrl::net.
target_link_libraries(sslrl_net PUBLIC sslrl::sim sslrl::tasks sslrl::skills
  PRIVATE sslrl_net_proto sslrl::options fmt::fmt ZLIB::ZLIB)
# Under SSLRL_FUZZ the decoders and the generated parsers carry libFuzzer's coverage hooks.
if(SSLRL_FUZZ)
  target_compile_options(sslrl_net PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(sslrl_net_proto PRIVATE -fsanitize=fuzzer-no-link)
endif()
