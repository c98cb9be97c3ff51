sslrl_add_test_suite(skills_tests
  SOURCES
    go_to_point_test.cpp
    shoot_test.cpp
    goalkeeper_test.cpp
  LIBS sslrl::skills)
