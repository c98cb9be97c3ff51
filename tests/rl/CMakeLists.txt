# rl tests: one file per source file of src/rl, plus test helpers (allocation counter,
# a step-counting chain).
sslrl_add_test_suite(rl_tests
  SOURCES
    alloc_counter.cpp
    rng_test.cpp
    mlp_test.cpp
    fast_exp_test.cpp
    products_test.cpp
    backprop_test.cpp
    thread_pool_test.cpp
    replay_buffer_test.cpp
    environment_test.cpp
    chain_env_test.cpp
    learner_test.cpp
    distributed_learner_test.cpp
    td_value_iteration_test.cpp
    q_learning_test.cpp
    td_evaluation_test.cpp
    model_file_test.cpp
  LIBS sslrl::rl)
# It replaces the global operator new and delete: a translation unit of its own, never merged
# into a unity build's.
set_source_files_properties(alloc_counter.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
