#pragma once
// `sslrl report`: trains (or reuses) and evaluates every shipped experiment and variant, and
// writes the results table, figures, weights and one HTML page (docs/experiments.md).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "app/experiment.hpp"

namespace sslrl::app {

struct ReportOptions {
  std::string experiments;               // comma list: exp5, exp5_competitive_keeper, exp5:delay_50ms
  std::string out = "report";            // report directory
  int seeds = 1;                         // training seeds per experiment and learner
  std::string learners = "td_value_iteration,q_learning";
  std::optional<std::int64_t> episodes;  // training episodes override (a tiny budget for tests)
  std::optional<int> test_episodes;      // test episodes override
  std::optional<std::string> precision;  // back-propagation arithmetic override: float64, float32
  int trajectories = 4;                  // episodes drawn in the trajectory figures
  int threads = 0;
  int jobs = 0;                          // experiments at once; 0: one per thread
  bool retrain = false;                  // ignore models already in DIR
  bool resume = false;                   // DIR must hold runs to continue
  bool figures = true;
  bool quiet = false;
};

// One experiment run of the report: a shipped file and one of its variants (or none).
struct ReportEntry {
  std::string stem;
  std::string variant;
  std::string_view text;
};

// The entries named by a comma list (empty: all), in shipped order, each variant separately
// (a file with variants stands for all of them). Throws InputError for an unknown name.
std::vector<ReportEntry> select_experiments(const std::string& list);

// The learners named by a comma list, in its order. Throws InputError for an unknown name.
std::vector<std::string> select_learners(const std::string& list);

CLI::App* add_report_command(CLI::App& app, ReportOptions& options);
int run_report(const ReportOptions& options, std::ostream& out);

}  // namespace sslrl::app
