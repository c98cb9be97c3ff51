# rl: MLP, back-propagation, TD value iteration, Q-learning. Knows no soccer.
add_library(sslrl_rl
  mlp.cpp
  backprop.cpp
  fast_exp.cpp
  products.cpp
  thread_pool.cpp
  replay_buffer.cpp
  learner.cpp
  model_file.cpp)
add_library(sslrl::rl ALIAS sslrl_rl)
target_include_directories(sslrl_rl PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sslrl_rl
  PUBLIC sslrl::common Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PRIVATE sslrl::options)
# fast_exp.cpp's float sigmoid: -fno-trapping-math lets GCC if-convert fast_expf's clamps and
# vectorise the loop (floating-point exceptions are never read here; the values are the same).
set_source_files_properties(fast_exp.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math
                                                    SKIP_UNITY_BUILD_INCLUSION ON)
