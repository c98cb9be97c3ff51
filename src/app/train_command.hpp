#pragma once
// `sslrl train` and `sslrl eval`: learn a skill from an experiment config with TD value
// iteration, and evaluate a learned model or a baseline on the experiment's fixed test
// episodes.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include "app/experiment.hpp"
#include "common/group.hpp"
#include "rl/mlp.hpp"
#include "tasks/evaluation.hpp"

namespace sslrl::app {

struct TrainOptions {
  std::string config;          // experiment file; empty: the embedded Experiment 1
  std::string variant;         // [variants.NAME] of the config; empty: none
  std::string out;             // run directory; empty: runs/<experiment name>
  std::optional<std::uint64_t> seed;
  std::optional<std::string> learner;  // override of [learning] algorithm
  int threads = 0;             // 0: all cores
  bool resume = false;
  std::optional<std::int64_t> episodes;  // override of [learning] episodes
  std::optional<std::string> precision;  // override of [learning] precision: float64, float32
  bool baseline = true;        // also evaluate the hand-coded skill on the same episodes
  bool quiet = false;          // no progress bar
  std::string world{kDefaultWorld};  // the world trained in (then randomised per [randomize])
  std::vector<std::string> eval_worlds{"ideal", "realistic"};  // the final evaluations
  // The ranks sharing this run (mpirun): rank 0 trains and writes, the others play their
  // share of the rollouts and evaluations (rl::Learner::set_group). nullptr: this process.
  const Group* group = nullptr;
};

struct EvalOptions {
  std::string config;
  std::string variant;
  std::string world{kDefaultWorld};  // world preset or file
  std::string model;           // model file of a learned skill
  std::string policy;          // "handcoded", "handcoded-simple" or "random" instead of --model
  std::optional<int> episodes; // default: the config's test_episodes
  std::string json;            // write the result here
  std::string record;          // write every test episode as a recording here (viewer replay)
  std::string log;             // write every test episode's vision as an SSL log file here
  int threads = 0;
};

struct WorldResult {
  std::string world;
  tasks::EvaluationSummary learned;
  std::optional<tasks::EvaluationSummary> handcoded;  // unless options.baseline is off
};

struct TrainResult {
  std::vector<WorldResult> worlds;  // one per options.eval_worlds, in that order
  std::int64_t episodes = 0;
  std::int64_t samples = 0;
  double seconds = 0.0;        // training wall time
  double cpu_seconds = 0.0;    // training CPU time, all threads
  rl::Mlp mlp;                 // the final model
};

// `sslrl train` on a loaded config: trains in x's world with the worlds drawn per episode
// from [randomize], writes the run directory (options.out, or runs/<name>), evaluates the
// model (and the baseline) in each of options.eval_worlds and returns the results. The config
// fields of `options` (config, variant, world) are not used.
TrainResult train_and_evaluate(ExperimentConfig x, const TrainOptions& options, std::ostream& out);

CLI::App* add_train_command(CLI::App& app, TrainOptions& options);
CLI::App* add_eval_command(CLI::App& app, EvalOptions& options);
int run_train(const TrainOptions& options, std::ostream& out);
int run_eval(const EvalOptions& options, std::ostream& out);

// Policies on the experiment's test episodes.
// With a group of several ranks, each plays its share and rank 0 gets the summary (the
// others: an empty one).
tasks::EvaluationSummary evaluate_learned(const ExperimentConfig& x, const tasks::ShootTask& task,
                                          const rl::Mlp& mlp, int episodes, int threads,
                                          const Group* group = nullptr);
tasks::EvaluationSummary evaluate_handcoded(const ExperimentConfig& x, const tasks::ShootTask& task,
                                            int episodes, int threads, const Group* group = nullptr);
tasks::EvaluationSummary evaluate_random(const ExperimentConfig& x, const tasks::ShootTask& task,
                                         int episodes, int threads);
// The first hand-coded baseline (5 m/s, no hysteresis, aiming at the task's target).
tasks::EvaluationSummary evaluate_handcoded_simple(const ExperimentConfig& x, const tasks::ShootTask& task,
                                                   int episodes, int threads);

// {experiment, policy, episodes, successes, success_rate, ci95, failures{...},
//  mean_time_to_goal_s}
std::string summary_json(const ExperimentConfig& x, std::string_view policy,
                         const tasks::EvaluationSummary& s);
// One line: "learned: 489/500 goals, 97.8% (95% CI 96.1-98.8%), mean time to goal 2.31 s; ..."
std::string summary_line(std::string_view policy, const tasks::EvaluationSummary& s,
                         bool pass = false);

}  // namespace sslrl::app
