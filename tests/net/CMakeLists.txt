sslrl_add_test_suite(net_tests
  SOURCES
    bridge_test.cpp
    codec_test.cpp
    convert_test.cpp
    sim_server_test.cpp
    ssl_log_test.cpp
    referee_test.cpp
    udp_test.cpp
    wire_conformance_test.cpp
    wire_layout_test.cpp
  # The converter tests build protobuf messages by hand, so they see the generated types.
  LIBS sslrl::net sslrl_net_proto)
# In a unity build's larger translation unit GCC 12 inlines deeper and reports a false
# -Wmaybe-uninitialized on RefereeConversion's std::optional<std::string>: compiled alone.
set_source_files_properties(convert_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# libFuzzer targets, one per decoder (clang only): cmake --preset fuzz && cmake --build
# --preset fuzz && build/fuzz/tests/net/fuzz_vision -max_total_time=60. docs/interop.md.
# CI (scripts/test.sh): cmake --build --preset fuzz --target sslrl_fuzz && ctest --preset fuzz
# runs each target SSLRL_FUZZ_RUNS inputs from a fixed seed on the corpus make_corpus writes
# (seeds encoded by our own encoders; SSL logs whose records hold them).
set(SSLRL_FUZZ_RUNS 20000 CACHE STRING "Inputs each fuzz target runs in the ctest fuzz pass")
if(SSLRL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SSLRL_FUZZ needs clang (libFuzzer); configure with the fuzz preset")
  endif()
  set(SSLRL_FUZZ_DECODERS vision robot_control robot_control_response simulator_command simulator_response grsim referee ssl_log
      tracked erforce_custom)
  set(decoder_index 1)
  foreach(decoder ${SSLRL_FUZZ_DECODERS})
    add_executable(fuzz_${decoder} fuzz/fuzz_decoder.cpp)
    target_compile_definitions(fuzz_${decoder} PRIVATE SSLRL_FUZZ_DECODER=${decoder_index})
    target_compile_options(fuzz_${decoder} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${decoder} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${decoder} PRIVATE sslrl::net sslrl::options)
    math(EXPR decoder_index "${decoder_index} + 1")
  endforeach()

  add_executable(fuzz_make_corpus fuzz/make_corpus.cpp)
  target_link_libraries(fuzz_make_corpus PRIVATE sslrl::net sslrl::options)
  list(TRANSFORM SSLRL_FUZZ_DECODERS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_targets)
  add_custom_target(sslrl_fuzz DEPENDS ${fuzz_targets} fuzz_make_corpus)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
  add_test(NAME fuzz.corpus COMMAND fuzz_make_corpus ${corpus})
  set_tests_properties(fuzz.corpus PROPERTIES FIXTURES_SETUP fuzz_corpus LABELS fuzz)
  # The log parser also starts from the committed logs of make_ssl_log_corpus (every branch).
  set(extra_corpus_ssl_log ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/ssl_log)
  foreach(decoder ${SSLRL_FUZZ_DECODERS})
    # Bounded and reproducible: a fixed seed, SSLRL_FUZZ_RUNS inputs after the corpus; a crash,
    # leak, sanitizer report or 10 s on one input fails the test (artifacts in fuzz_artifacts/).
    add_test(NAME fuzz.${decoder}
      COMMAND fuzz_${decoder} -seed=1 -runs=${SSLRL_FUZZ_RUNS} -timeout=10 -rss_limit_mb=2048
              -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz_artifacts/${decoder}- ${corpus}/${decoder} ${extra_corpus_${decoder}})
    set_tests_properties(fuzz.${decoder} PROPERTIES FIXTURES_REQUIRED fuzz_corpus LABELS fuzz TIMEOUT 300)
  endforeach()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_artifacts)
  # Writes the seed corpus of fuzz_ssl_log (committed in fuzz/corpus/ssl_log): logs made with
  # sslrl's own writer that reach every branch of the record parser.
  add_executable(make_ssl_log_corpus fuzz/make_ssl_log_corpus.cpp)
  target_link_libraries(make_ssl_log_corpus PRIVATE sslrl::net sslrl::options)
endif()
