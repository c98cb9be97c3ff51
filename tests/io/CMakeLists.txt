sslrl_add_test_suite(io_tests
  SOURCES recording_test.cpp
  LIBS sslrl::io sslrl::tasks)
