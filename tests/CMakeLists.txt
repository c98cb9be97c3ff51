# One test executable per layer; each test file mirrors a source file
# (src/sim/step.cpp <-> tests/sim/step_test.cpp).
function(sslrl_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} sslrl::options GTest::gtest GTest::gtest_main)
  # The test files at -O1 in the Release build and -O0 in the sanitizer build (RelWithDebInfo:
  # the asan and fuzz presets): the libraries they test keep -O3 / -O2, the values are the same
  # bits at any level (-ffp-contract=off, SSE2, no -ffast-math), and a GoogleTest file compiles
  # in about 0.6x the time with GCC at -O1 and 0.4x with clang's ASan at -O0
  # (docs/performance.md, "Building and testing").
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1> $<$<CONFIG:RelWithDebInfo>:-O0>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(sim)
add_subdirectory(rl)
add_subdirectory(perception)
add_subdirectory(skills)
add_subdirectory(tasks)
add_subdirectory(app)
add_subdirectory(io)
add_subdirectory(web)
add_subdirectory(net)
