# app: the command-line front door (sslrl sim|bench ...). The library holds everything but
# main() so the tests can drive scene loading and the commands directly.
add_library(sslrl_app_lib STATIC
  atomic_file.cpp
  bench_command.cpp
  option_values.cpp
  run.cpp
  run_directory.cpp
  scene.cpp
  toml_reader.cpp
  sim_command.cpp
  trajectory_json.cpp
  experiment.cpp
  world.cpp
  train_command.cpp
  report_command.cpp
  seed_stats.cpp
  figures.cpp
  record_episodes.cpp
  serve_command.cpp
  net_commands.cpp
  version.cpp)
add_library(sslrl::app ALIAS sslrl_app_lib)
# The shipped world presets (worlds/*.toml), compiled in: --world NAME works from any directory.
file(GLOB SSLRL_SHIPPED_WORLDS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/worlds/*.toml)
list(SORT SSLRL_SHIPPED_WORLDS)
set(SSLRL_WORLDS_TEXT "")
foreach(file IN LISTS SSLRL_SHIPPED_WORLDS)
  get_filename_component(stem ${file} NAME_WE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} text)
  string(APPEND SSLRL_WORLDS_TEXT "{\"${stem}\", R\"sslrl_toml(${text})sslrl_toml\"},\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/app/shipped_worlds.inc
  CONTENT "@SSLRL_WORLDS_TEXT@" @ONLY)
target_include_directories(sslrl_app_lib PUBLIC ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The embedded default experiment is the shipped file, as a raw string literal.
set(SSLRL_DEFAULT_EXPERIMENT ${PROJECT_SOURCE_DIR}/experiments/exp1_stationary_ball.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SSLRL_DEFAULT_EXPERIMENT})
file(READ ${SSLRL_DEFAULT_EXPERIMENT} SSLRL_DEFAULT_EXPERIMENT_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/app/default_experiment.inc
  CONTENT "R\"sslrl_toml(@SSLRL_DEFAULT_EXPERIMENT_TEXT@)sslrl_toml\"\n" @ONLY)
# Every shipped experiment (experiments/*.toml), for `sslrl report` from any directory.
file(GLOB SSLRL_SHIPPED_EXPERIMENTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/experiments/*.toml)
list(SORT SSLRL_SHIPPED_EXPERIMENTS)
set(SSLRL_SHIPPED_TEXT "")
foreach(file IN LISTS SSLRL_SHIPPED_EXPERIMENTS)
  get_filename_component(stem ${file} NAME_WE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} text)
  string(APPEND SSLRL_SHIPPED_TEXT "{\"${stem}\", R\"sslrl_toml(${text})sslrl_toml\"},\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/app/shipped_experiments.inc
  CONTENT "@SSLRL_SHIPPED_TEXT@" @ONLY)
target_link_libraries(sslrl_app_lib
  PUBLIC sslrl::sim sslrl::tasks sslrl::rl sslrl::io sslrl::web sslrl::net sslrl::dist CLI11::CLI11 benchmark::benchmark nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE sslrl::options tomlplusplus::tomlplusplus)
# The command-line layer (options, configs, reports, files, the commands' set-up) at -O1 in the
# Release build: no hot path lives here (a step, a decision and a back-propagation are in sim,
# skills, tasks and rl, at -O3), the values are the same bits at any level (-ffp-contract=off,
# SSE2, no -ffast-math), and its units, the heaviest of the build (toml++, nlohmann::json, fmt
# and CLI11 in one), compile with GCC in about 0.65x the time (docs/performance.md, "Building
# and testing"). The sanitizer build keeps -O2: clang with ASan took as long at -O1.
set(SSLRL_APP_OPT $<$<CONFIG:Release>:-O1>)
target_compile_options(sslrl_app_lib PRIVATE ${SSLRL_APP_OPT})
# Multi-config generators have no CMAKE_BUILD_TYPE; the generator expression covers both.
target_compile_definitions(sslrl_app_lib PRIVATE
  SSLRL_VERSION="${PROJECT_VERSION}"
  SSLRL_BUILD_TYPE="$<IF:$<CONFIG:>,unknown,$<CONFIG>>")

add_executable(sslrl main.cpp)
target_link_libraries(sslrl PRIVATE sslrl_app_lib sslrl::options)
target_compile_options(sslrl PRIVATE ${SSLRL_APP_OPT})
# The benchmark cases (bench/) register themselves from static initialisers, so their object
# files are linked in whole; `sslrl bench` runs whatever is there.
if(TARGET sslrl_bench_cases)
  target_link_libraries(sslrl PRIVATE sslrl_bench_cases)
endif()
