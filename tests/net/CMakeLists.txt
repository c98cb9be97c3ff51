sslrl_add_test_suite(net_tests
  SOURCES
    bridge_test.cpp
    codec_test.cpp
    convert_test.cpp
    ssl_log_test.cpp
    tracker_test.cpp
    udp_test.cpp
  # The converter tests build protobuf messages by hand, so they see the generated types.
  LIBS sslrl::net sslrl_net_proto)
