# Google Benchmark cases as an OBJECT library, so their static registrations are linked
# both into the standalone `sslrl_benchmarks` and into `sslrl bench`.
add_library(sslrl_bench_cases OBJECT sim_bench.cpp)
target_link_libraries(sslrl_bench_cases PUBLIC sslrl::sim benchmark::benchmark PRIVATE sslrl::options)
if(TARGET sslrl_rl AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/rl_bench.cpp)
  target_sources(sslrl_bench_cases PRIVATE rl_bench.cpp)
  target_link_libraries(sslrl_bench_cases PUBLIC sslrl::rl)
endif()
if(TARGET sslrl_tasks)
  target_sources(sslrl_bench_cases PRIVATE tasks_bench.cpp)
  target_link_libraries(sslrl_bench_cases PUBLIC sslrl::tasks)
endif()

if(SSLRL_BUILD_BENCHMARKS)
  add_executable(sslrl_benchmarks $<TARGET_OBJECTS:sslrl_bench_cases>)
  target_link_libraries(sslrl_benchmarks PRIVATE sslrl_bench_cases benchmark::benchmark_main)
endif()
