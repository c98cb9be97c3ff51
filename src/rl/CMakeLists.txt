# rl: MLP, back-propagation, TD value iteration, Q-learning. Knows no soccer.
add_library(sslrl_rl
  mlp.cpp
  backprop.cpp
  thread_pool.cpp
  replay_buffer.cpp
  learner.cpp
  model_file.cpp)
add_library(sslrl::rl ALIAS sslrl_rl)
target_include_directories(sslrl_rl PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sslrl_rl
  PUBLIC sslrl::common Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PRIVATE sslrl::options)
