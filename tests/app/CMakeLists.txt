sslrl_add_test_suite(app_tests
  SOURCES
    atomic_file_test.cpp
    bench_command_test.cpp
    experiment_test.cpp
    world_test.cpp
    main_test.cpp
    option_values_test.cpp
    run_test.cpp
    run_directory_test.cpp
    train_command_test.cpp
    scene_test.cpp
    sim_command_test.cpp
    trajectory_json_test.cpp
    shipped_experiments_test.cpp
    report_command_test.cpp
    seed_stats_test.cpp
    record_episodes_test.cpp
    episode_log_test.cpp
    net_commands_test.cpp
  LIBS sslrl_app_lib)
# main_test.cpp runs the real binary as a subprocess; scene tests read the shipped example.
target_compile_definitions(app_tests PRIVATE
  SSLRL_BINARY="$<TARGET_FILE:sslrl>"
  SSLRL_EXAMPLE_SCENE="${PROJECT_SOURCE_DIR}/src/app/scenes/example_shot.toml"
  SSLRL_EXP1_CONFIG="${PROJECT_SOURCE_DIR}/experiments/exp1_stationary_ball.toml"
  SSLRL_EXPERIMENTS_DIR="${PROJECT_SOURCE_DIR}/experiments")
add_dependencies(app_tests sslrl)

# mpirun on localhost (docs/scaling.md): only in a build with MPI, and not under the
# sanitizers (Open MPI's own allocations would be reported as leaks).
find_program(SSLRL_MPIRUN NAMES mpirun mpiexec)
if(SSLRL_MPI AND SSLRL_MPIRUN AND NOT SSLRL_SANITIZE)
  add_test(NAME mpi_train_and_report_on_two_ranks
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:sslrl> ${SSLRL_MPIRUN}
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_test_scratch)
  # COST: its rough seconds, so that it starts among the first (slow_tests.cmake).
  set_tests_properties(mpi_train_and_report_on_two_ranks PROPERTIES TIMEOUT 900 COST 37)
endif()
# The longest discovered tests start first (read by ctest after gtest_discover_tests' list).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/slow_tests.cmake)
