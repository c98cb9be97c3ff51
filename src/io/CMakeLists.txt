# io: episode recordings (sslrl eval --record), read back by the viewer's replay.
add_library(sslrl_io recording.cpp)
add_library(sslrl::io ALIAS sslrl_io)
target_include_directories(sslrl_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(sslrl_io PUBLIC sslrl::sim nlohmann_json::nlohmann_json PRIVATE sslrl::options fmt::fmt)
