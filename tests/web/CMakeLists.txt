sslrl_add_test_suite(web_tests
  SOURCES frame_hub_test.cpp live_session_test.cpp server_test.cpp
  LIBS sslrl::web sslrl::rl PkgConfig::HTTPLIB)

# The browser test: Debian's chromium driven headless by playwright-core (npm, from the
# committed package-lock.json; the script runs `npm ci` itself when node_modules is missing).
find_program(SSLRL_NODE node)
if(SSLRL_NODE AND EXISTS /usr/bin/chromium)
  add_test(NAME web.browser_viewer
    COMMAND ${SSLRL_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.mjs $<TARGET_FILE:sslrl>
            ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
  # Mostly waiting (a browser, a server and fixed pauses): it runs beside the other tests, started
  # among the first (COST: its rough seconds, tests/app/slow_tests.cmake), not alone at the end.
  set_tests_properties(web.browser_viewer PROPERTIES TIMEOUT 180 COST 17)
else()
  # Missing tools must not pass silently: the test is there and fails, saying why.
  add_test(NAME web.browser_viewer
    COMMAND sh -c "echo 'web.browser_viewer needs node and /usr/bin/chromium: run scripts/install-deps.sh'; exit 1")
endif()
# httplib.h's <resolv.h> defines _res, which breaks Eigen included after it (src/web/CMakeLists.txt).
set_source_files_properties(server_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
