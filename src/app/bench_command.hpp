#pragma once
// `sslrl bench`: runs the Google Benchmark cases linked into the binary (bench/, target
// sslrl_bench_cases) through a reporter of our own, prints a table and optionally writes the
// figures as JSON (schema in docs/cli.md).

#include <benchmark/benchmark.h>

#include <CLI/CLI.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace sslrl::app {

struct BenchOptions {
  std::string filter = "all";  // Google Benchmark regex; a leading '-' negates it
  std::string json_path;       // empty: no JSON output
  double min_time = 0.5;       // s of measurement per case at least
};

CLI::App* add_bench_command(CLI::App& parent, BenchOptions& options);

// Runs the command; returns the exit code: 0 ok, 1 no cases linked / a case failed / output
// not written. Throws InputError (exit code 2) for a bad --filter.
int run_bench(const BenchOptions& options, std::ostream& out);

// One reported run, with times in ns per iteration.
struct BenchFigures {
  std::string name;
  bool aggregate = false;  // a mean/median/stddev row of repeated runs
  std::string error;       // non-empty if the case reported an error
  std::int64_t iterations = 0;
  double real_time_ns = 0.0;               // ns of wall time per iteration
  double cpu_time_ns = 0.0;                // ns of CPU time per iteration
  double items_per_second = 0.0;           // from SetItemsProcessed, 0 if unset
  double throughput = 0.0;                 // per s, in throughput_unit
  std::string throughput_unit;             // "control steps/s", "decisions/s", "items/s" or ""
  std::map<std::string, double> counters;  // every user counter, as Google Benchmark reports it
};

// The throughput of a run: a rate counter named "control_steps" or "decisions" (or any other
// rate counter, named after it), else items_per_second labelled by the case's SetLabel() or
// "items".
BenchFigures figures_of(const benchmark::BenchmarkReporter::Run& run);

// Collects the runs and prints a table row for each as it completes.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit CollectingReporter(std::ostream& table) : table_(table) {}

  bool ReportContext(const Context& context) override;
  void ReportRuns(const std::vector<Run>& runs) override;

  const std::vector<BenchFigures>& figures() const { return figures_; }
  // Machine facts from ReportContext: host name, CPUs, clock, frequency scaling, load.
  const nlohmann::ordered_json& context() const { return context_; }

 private:
  std::ostream& table_;
  std::size_t name_width_ = 20;
  std::vector<BenchFigures> figures_;
  nlohmann::ordered_json context_ = nlohmann::ordered_json::object();
};

}  // namespace sslrl::app
