#include "app/bench_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/scene.hpp"
#include "test_util.hpp"

namespace sslrl::app {
namespace {

// Cases registered in this test binary only, so run_bench() has something real to run.
void BM_AppTestControlSteps(benchmark::State& state) {
  double x = 1.0;
  for (auto _ : state) {
    x = std::sqrt(x + 1.0);
    benchmark::DoNotOptimize(x);
  }
  state.counters["control_steps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AppTestControlSteps);

void BM_AppTestLabelledItems(benchmark::State& state) {
  double x = 1.0;
  for (auto _ : state) {
    x = std::sqrt(x + 2.0);
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("decisions");
}
BENCHMARK(BM_AppTestLabelledItems);

TEST(BenchCommand, RunsCasesAndWritesFigures) {
  testing::ScratchDir dir;
  BenchOptions o;
  o.filter = "BM_AppTest";
  o.min_time = 0.01;
  o.json_path = dir.file("bench.json");
  std::ostringstream out;
  ASSERT_EQ(run_bench(o, out), 0);
  EXPECT_NE(out.str().find("BM_AppTestControlSteps"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("control steps/s"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("decisions/s"), std::string::npos) << out.str();

  const auto j = nlohmann::json::parse(testing::read_file(o.json_path));
  ASSERT_EQ(j["benchmarks"].size(), 2u);
  const auto& steps = j["benchmarks"][0];
  EXPECT_EQ(steps["name"], "BM_AppTestControlSteps");
  EXPECT_GT(steps["iterations"].get<double>(), 0);
  EXPECT_GT(steps["real_time_ns"].get<double>(), 0.0);
  EXPECT_GT(steps["cpu_time_ns"].get<double>(), 0.0);
  EXPECT_EQ(steps["throughput_unit"], "control steps/s");
  EXPECT_GT(steps["counters"]["control_steps"].get<double>(), 0.0);
  const auto& decisions = j["benchmarks"][1];
  EXPECT_EQ(decisions["throughput_unit"], "decisions/s");
  EXPECT_GT(decisions["items_per_second"].get<double>(), 0.0);
  EXPECT_EQ(decisions["items_per_second"], decisions["throughput"]);
  EXPECT_GT(j["context"]["num_cpus"].get<int>(), 0);
  EXPECT_EQ(j["context"]["filter"], "BM_AppTest");
  EXPECT_EQ(dir.entries(), 1);
}

TEST(BenchCommand, FilterMatchingNothingIsBadInput) {
  BenchOptions o;
  o.filter = "NoSuchCase";
  std::ostringstream out;
  try {
    run_bench(o, out);
    FAIL() << "accepted a filter that matches nothing";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--filter"), std::string::npos) << m;
    EXPECT_NE(m.find("BM_AppTestControlSteps"), std::string::npos) << m;
  }
  EXPECT_EQ(out.str(), "");
}

TEST(BenchCommand, InvalidRegexIsBadInput) {
  BenchOptions o;
  o.filter = "(";
  std::ostringstream out;
  try {
    run_bench(o, out);
    FAIL() << "accepted an invalid regex";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a valid regular expression"), std::string::npos)
        << e.what();
  }
}

TEST(BenchCommand, FiguresConvertTimeUnitsToNanoseconds) {
  benchmark::BenchmarkReporter::Run run;
  run.run_name.function_name = "BM_X";
  run.iterations = 1000;
  run.time_unit = benchmark::kMicrosecond;
  run.real_accumulated_time = 0.002;  // s over all iterations: 2 us each
  run.cpu_accumulated_time = 0.001;
  const BenchFigures f = figures_of(run);
  EXPECT_EQ(f.name, "BM_X");
  EXPECT_NEAR(f.real_time_ns, 2000.0, 1e-6);
  EXPECT_NEAR(f.cpu_time_ns, 1000.0, 1e-6);
  EXPECT_EQ(f.throughput_unit, "");  // no rate counters, no items
}

TEST(BenchCommand, UnlabelledItemsAreItems) {
  benchmark::BenchmarkReporter::Run run;
  run.run_name.function_name = "BM_Y";
  run.counters["items_per_second"] = benchmark::Counter(5e6, benchmark::Counter::kIsRate);
  run.counters["substeps"] = benchmark::Counter(4);
  const BenchFigures f = figures_of(run);
  EXPECT_EQ(f.throughput_unit, "items/s");
  EXPECT_DOUBLE_EQ(f.throughput, 5e6);
  EXPECT_DOUBLE_EQ(f.counters.at("substeps"), 4.0);
}

}  // namespace
}  // namespace sslrl::app
