#include "app/option_values.hpp"
#include "app/train_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <nlohmann/json.hpp>
#include <csignal>
#include <ostream>
#include <sstream>

#include "app/atomic_file.hpp"
#include "app/net_commands.hpp"
#include "app/record_episodes.hpp"
#include "app/run_directory.hpp"
#include "app/scene.hpp"
#include "common/bytes.hpp"
#include "dist/cluster.hpp"
#include "rl/model_file.hpp"
#include "rl/learned_policy.hpp"

namespace sslrl::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModelFile = "model.sslrl";
constexpr const char* kMetricsFile = "metrics.csv";
constexpr const char* kEvalFile = "eval.json";
constexpr const char* kConfigFile = "config.toml";
constexpr const char* kWeightsFile = "weights.md";

ExperimentConfig load_config(const std::string& path, const std::string& variant, const WorldPreset& world) {
  if (path.empty()) {
    if (!variant.empty()) throw InputError("--variant needs an experiment config file");
    return default_experiment(&world);
  }
  return load_experiment_file(path, variant, &world);
}

std::string randomized_keys(const tasks::ShootTaskConfig& t) {
  std::string s;
  for (const auto& e : t.randomize.entries) s += (s.empty() ? "" : ", ") + e.param->name();
  return s;
}

int resolve_threads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void write_text_atomically(const fs::path& path, std::string_view text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

rl::ModelInfo model_info(const ExperimentConfig& x, std::int64_t episodes, std::int64_t samples) {
  rl::ModelInfo info;
  info.feature_names = tasks::ShootTask(x.task).feature_names();
  info.algorithm = x.algorithm;
  info.training_config = x.learner;
  info.episodes = episodes;
  info.samples = samples;
  info.extra = {{"experiment", x.name}, {"variant", x.variant}, {"config_toml", x.text},
                {"world", x.world}, {"randomized", randomized_keys(x.task)}};
  return info;
}

// A checkpoint: the network, the learner's whole state and the run record (run_directory.hpp).
rl::ModelInfo checkpoint_info(const ExperimentConfig& x, rl::LearnerState state, const RunRecord& run) {
  rl::ModelInfo info = model_info(x, state.episodes, state.samples);
  info.extra["run"] = run_record_json(run);
  info.training_state = std::move(state);
  return info;
}

// The header line, without its newline.
std::string metrics_header() {
  std::string h = "episodes,samples,seconds,test_episodes,successes,success_rate,ci95_lo,ci95_hi";
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) {
    h += fmt::format(",{}", tasks::outcome_name(o));
  }
  return h + ",loss";
}

std::size_t metrics_columns() {
  const std::string h = metrics_header();
  return static_cast<std::size_t>(std::count(h.begin(), h.end(), ',')) + 1;
}

// One row, without its newline.
std::string metrics_row(std::int64_t episodes, std::int64_t samples, double seconds,
                        const rl::EpisodeStats& s, double loss) {
  const tasks::Interval ci = tasks::wilson_interval(s.successes(), s.episodes);
  std::string row = fmt::format("{},{},{:.2f},{},{},{:.4f},{:.4f},{:.4f}", episodes, samples,
                                seconds, s.episodes, s.successes(), s.success_rate(), ci.lo, ci.hi);
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) row += fmt::format(",{}", s.count(o));
  return row + fmt::format(",{:.6g}", loss);
}

// The command that continues an interrupted run.
std::string resume_command(const ExperimentConfig& x, const TrainOptions& o, const fs::path& dir) {
  std::string cmd = "sslrl train";
  if (!x.source.empty() && x.source.front() != '<') cmd += " " + x.source;
  if (!x.variant.empty()) cmd += " --variant " + x.variant;
  cmd += " --out " + dir.string();
  if (o.learner) cmd += " --learner " + *o.learner;
  if (o.seed) cmd += fmt::format(" --seed {}", *o.seed);
  if (o.episodes) cmd += fmt::format(" --episodes {}", *o.episodes);
  if (o.precision) cmd += " --precision " + *o.precision;
  if (o.world != kDefaultWorld) cmd += " --world " + o.world;
  if (o.eval_worlds != TrainOptions{}.eval_worlds) cmd += fmt::format(" --eval-worlds {}", fmt::join(o.eval_worlds, ","));
  return cmd + " --resume";
}

// A one-line progress display on a terminal: redrawn in place with \r. Elsewhere (a log
// file, CI) one plain line per evaluation.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}

  void update(const rl::Progress& p, std::int64_t start_episode) {
    if (!enabled_ || !tty_) return;
    const double done = static_cast<double>(p.episodes - start_episode);
    const double total = static_cast<double>(p.max_episodes - start_episode);
    const double frac = total > 0 ? done / total : 1.0;
    const double eta = frac > 0 ? p.seconds * (1.0 - frac) / frac : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::string eval = p.last_evaluation
                           ? fmt::format("test success {:.1f}%", 100.0 * p.last_evaluation->success_rate())
                           : std::string("no evaluation yet");
    fmt::print(stderr, "\r[{}] {}/{} episodes, {}, ETA {:.0f} s   ", bar, p.episodes,
               p.max_episodes, eval, eta);
  }
  void evaluation(const rl::EpisodeStats& s, double seconds) {
    if (!enabled_) return;
    if (tty_) fmt::print(stderr, "\n");
    fmt::print(stderr, "  after {} episodes ({:.1f} s): {}/{} test successes ({:.1f}%)\n",
                s.after_episodes, seconds, s.successes(), s.episodes, 100.0 * s.success_rate());
  }
  void finish() {
    if (enabled_ && tty_) fmt::print(stderr, "\n");
  }

 private:
  bool enabled_;
  bool tty_;
};

}  // namespace

std::string summary_line(std::string_view policy, const tasks::EvaluationSummary& s, bool pass) {
  const tasks::Interval ci = s.ci95();
  std::string failures;
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) {
    if (s.count(o) > 0) failures += fmt::format(" {} {},", tasks::outcome_name(o), s.count(o));
  }
  if (s.count(rl::kOutcomeTruncated) > 0) failures += fmt::format(" truncated {},", s.count(rl::kOutcomeTruncated));
  if (!failures.empty()) failures.pop_back();
  return fmt::format("{:<10} {:>4}/{} {}  {:5.1f}%  (95% CI {:.1f}-{:.1f}%)  mean time to {} {}  failures:{}",
                     policy, s.successes, s.episodes, pass ? "received" : "goals",  100.0 * s.success_rate(), 100.0 * ci.lo,
                     100.0 * ci.hi, pass ? "reception" : "goal",
                     s.mean_time_to_goal >= 0 ? fmt::format("{:.2f} s", s.mean_time_to_goal) : "-",
                     failures.empty() ? " none" : failures);
}

std::string summary_json(const ExperimentConfig& x, std::string_view policy,
                         const tasks::EvaluationSummary& s) {
  nlohmann::json failures = nlohmann::json::object();
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) {
    failures[std::string(tasks::outcome_name(o))] = s.count(o);
  }
  failures["truncated"] = s.count(rl::kOutcomeTruncated);
  const tasks::Interval ci = s.ci95();
  nlohmann::json j = {{"experiment", x.name},
                      {"world", x.world},
                      {"policy", policy},
                      {"episodes", s.episodes},
                      {"test_seed", x.learner.test_seed},
                      {"success", x.task.target_mode == tasks::TargetMode::receiver ? "received" : "goal"},
                      {"successes", s.successes},
                      {"success_rate", s.success_rate()},
                      {"ci95", {ci.lo, ci.hi}},
                      {"failures", failures},
                      {"mean_time_to_goal_s", s.mean_time_to_goal >= 0 ? nlohmann::json(s.mean_time_to_goal)
                                                                       : nlohmann::json(nullptr)}};
  return j.dump(2);
}

namespace {
// The episodes of `seeds` with `make_stepper`'s policy; with a group of several ranks each
// plays the seeds i with i % size == rank and rank 0 gets every result, in seed order (the
// others: none).
std::vector<tasks::EpisodeResult> play_episodes(const tasks::ShootTask& task, std::span<const std::uint64_t> seeds,
                                                const std::function<tasks::Stepper()>& make_stepper,
                                                rl::ThreadPool& pool, const Group* group) {
  if (!group || group->size() == 1) return tasks::run_episodes(task, seeds, make_stepper, pool);
  return gather_dealt(*group, tasks::run_episodes(task, my_share(*group, seeds), make_stepper, pool), seeds.size());
}
}  // namespace

tasks::EvaluationSummary evaluate_learned(const ExperimentConfig& x, const tasks::ShootTask& task,
                                          const rl::Mlp& mlp, int episodes, int threads, const Group* group) {
  rl::ThreadPool pool(resolve_threads(threads));
  const auto seeds = rl::test_episode_seeds(x.learner.test_seed, episodes);
  const double gamma = x.learner.gamma;
  auto results = play_episodes(task, seeds, [&]() -> tasks::Stepper {
    auto policy = std::make_shared<rl::LearnedPolicy<tasks::ShootTask>>(task, mlp, gamma);
    return [&task, policy](tasks::ShootEpisode& e) { return task.step(e, (*policy)(task.view(e))); };
  }, pool, group);
  return tasks::summarize(results);
}

namespace {
tasks::EvaluationSummary evaluate_agent(const ExperimentConfig& x, const tasks::ShootTask& task, int episodes,
                                        int threads, const skills::ShootParams& params, bool best_gap,
                                        const Group* group = nullptr) {
  rl::ThreadPool pool(resolve_threads(threads));
  const auto seeds = rl::test_episode_seeds(x.learner.test_seed, episodes);
  auto results = play_episodes(task, seeds, [&]() -> tasks::Stepper {
    auto agent = std::make_shared<tasks::HandcodedAgent>(task, params, best_gap);
    return [&task, agent](tasks::ShootEpisode& e) {
      if (e.decisions() == 0) agent->reset();
      return task.step(e, *agent);
    };
  }, pool, group);
  return tasks::summarize(results);
}
}  // namespace

tasks::EvaluationSummary evaluate_handcoded(const ExperimentConfig& x, const tasks::ShootTask& task,
                                            int episodes, int threads, const Group* group) {
  return evaluate_agent(x, task, episodes, threads, task.config().handcoded, true, group);
}

tasks::EvaluationSummary evaluate_handcoded_simple(const ExperimentConfig& x, const tasks::ShootTask& task,
                                                   int episodes, int threads) {
  return evaluate_agent(x, task, episodes, threads, skills::simple_shoot_params(), false);
}

tasks::EvaluationSummary evaluate_random(const ExperimentConfig& x, const tasks::ShootTask& task,
                                         int episodes, int threads) {
  rl::ThreadPool pool(resolve_threads(threads));
  const auto seeds = rl::test_episode_seeds(x.learner.test_seed, episodes);
  // The random policy has a generator of its own, seeded from the episode's seed as
  // rl::run_episode seeds stochastic policies, so it is the same whatever the thread count.
  auto results = tasks::run_episodes(task, seeds, [&]() -> tasks::Stepper {
    auto rng = std::make_shared<rl::Rng>(0);
    return [&task, rng](tasks::ShootEpisode& e) {
      if (e.decisions() == 0) *rng = rl::Rng(rl::derive_seed(e.seed(), rl::kExploreStream, 0));
      const int a = rng->below(task.num_actions());
      return task.step(e, a);
    };
  }, pool);
  return tasks::summarize(results);
}

CLI::App* add_train_command(CLI::App& app, TrainOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Learn a skill with TD value iteration (thesis Algorithm 5/8) from an experiment config, "
      "then evaluate it and the hand-coded baseline on the same fixed test episodes. Writes "
      "DIR/model.sslrl, metrics.csv (one row per evaluation), eval.json, weights.md, config.toml.");
  cmd->add_option("config", o.config,
                  "Experiment config (TOML, see experiments/); default: the embedded Experiment 1")
      ->check(CLI::ExistingFile);
  cmd->add_option("--variant", o.variant, "A [variants.NAME] of the config (see its file)");
  cmd->add_option("--out", o.out, "Run directory (default: runs/<experiment name>)");
  cmd->add_option("--learner", o.learner,
                  "td_value_iteration (V(s) with a look-ahead, the thesis) or q_learning (Q(s, .), model-free); "
                  "overrides [learning] algorithm")
      ->check(CLI::IsMember({"td_value_iteration", "q_learning"}));
  cmd->add_option("--seed", o.seed, "Run seed (overrides [learning] seed)")
      ->check(unsigned_in(0, std::numeric_limits<std::uint64_t>::max()));
  cmd->add_option("--threads", o.threads, "Rollout threads; 0 = all cores (results do not depend on it)")
      ->check(integer_in(0, 256));
  cmd->add_option("--episodes", o.episodes, "Training episodes (overrides [learning] episodes)")
      ->check(integer_in(1, 100000000));
  cmd->add_option("--precision", o.precision,
                  "Back-propagation arithmetic: float64 (the default) or float32, about half the cost "
                  "with other results (docs/learning.md); overrides [learning] precision")
      ->check(CLI::IsMember({"float64", "float32"}));
  cmd->add_flag("--resume", o.resume,
                "Continue from DIR/model.sslrl (the last checkpoint) instead of starting afresh");
  cmd->add_flag("!--no-baseline", o.baseline, "Skip the hand-coded baseline's evaluation");
  cmd->add_option("--world", o.world,
                  fmt::format("World to train in, worlds drawn around it per [randomize]: {} or a world file "
                              "(default {})", shipped_world_names(), kDefaultWorld));
  cmd->add_option("--eval-worlds", o.eval_worlds,
                  "Comma list of worlds to evaluate the skill in after training (default: ideal,realistic)")
      ->delimiter(',')
      ->expected(1);
  cmd->add_flag("--quiet", o.quiet, "No progress output");
  return cmd;
}

CLI::App* add_eval_command(CLI::App& app, EvalOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "eval", "Evaluate a learned model or a baseline policy on an experiment's fixed test episodes");
  cmd->add_option("config", o.config,
                  "Experiment config (TOML); default: the embedded Experiment 1")
      ->check(CLI::ExistingFile);
  cmd->add_option("--variant", o.variant, "A [variants.NAME] of the config (see its file)");
  cmd->add_option("--world", o.world,
                  fmt::format("World to play in: {} or a world file (default {})", shipped_world_names(), kDefaultWorld));
  auto* model = cmd->add_option("--model", o.model, "Model file written by 'sslrl train'")
                    ->check(CLI::ExistingFile);
  auto* policy = cmd->add_option("--policy", o.policy,
                                 "A baseline instead of a model: handcoded (the fair baseline), handcoded-simple "
                                 "(the first one: 5 m/s, no hysteresis) or random")
                     ->check(CLI::IsMember({"handcoded", "handcoded-simple", "random"}));
  model->excludes(policy);
  policy->excludes(model);
  cmd->add_option("--episodes", o.episodes, "Test episodes (default: the config's test_episodes)")
      ->check(integer_in(1, 1000000));
  cmd->add_option("--json", o.json, "Write the result as JSON to this file");
  cmd->add_option("--record", o.record,
                  "Also write each test episode (60 Hz frames, events, outcome) to DIR/episode_NNNN.json "
                  "and DIR/index.json, for 'sslrl serve --records DIR'");
  cmd->add_option("--threads", o.threads, "Threads; 0 = all cores")->check(integer_in(0, 256));
  return cmd;
}

int run_eval(const EvalOptions& o, std::ostream& out) {
  if (o.model.empty() && o.policy.empty()) {
    throw InputError("eval: give --model FILE or --policy handcoded|handcoded-simple|random");
  }
  if (!o.json.empty()) {
    if (const std::string e = check_output_path(o.json); !e.empty()) throw InputError(fmt::format("--json: {}", e));
  }
  if (!o.record.empty()) prepare_record_dir(o.record);
  if (!o.log.empty()) {
    if (const std::string e = check_output_path(o.log); !e.empty()) throw InputError(fmt::format("--log: {}", e));
  }
  const WorldPreset world = load_world(o.world);
  const ExperimentConfig x = load_config(o.config, o.variant, world);
  const tasks::ShootTask task(x.task);
  const int episodes = o.episodes.value_or(x.test_episodes);
  tasks::EvaluationSummary s;
  std::string name;
  std::shared_ptr<const rl::Mlp> learned_mlp;  // for --record
  if (!o.model.empty()) {
    rl::LoadedModel m;
    try {
      m = load_skill_model(o.model, x);
    } catch (const rl::ModelFileError& e) {
      throw InputError(e.what());
    }
    s = evaluate_learned(x, task, m.mlp, episodes, o.threads);
    name = "learned";
    learned_mlp = std::make_shared<const rl::Mlp>(std::move(m.mlp));
  } else {
    s = o.policy == "handcoded"          ? evaluate_handcoded(x, task, episodes, o.threads)
        : o.policy == "handcoded-simple" ? evaluate_handcoded_simple(x, task, episodes, o.threads)
                                         : evaluate_random(x, task, episodes, o.threads);
    name = o.policy;
  }
  out << x.title << " (" << x.source << "), world " << x.world << ", " << episodes
      << " test episodes from seed " << x.learner.test_seed << "\n";
  out << summary_line(name, s, task.is_pass()) << "\n";
  if (!o.json.empty()) write_text_atomically(o.json, summary_json(x, name, s) + "\n");
  auto make_policy = [&] {
    return learned_mlp                   ? web::EpisodePolicy::learned(learned_mlp, x.learner.gamma)
           : o.policy == "handcoded"        ? web::EpisodePolicy::handcoded()
           : o.policy == "handcoded-simple" ? web::EpisodePolicy::handcoded_simple()
                                            : web::EpisodePolicy::random();
  };
  if (!o.record.empty()) {
    const RecordSummary r = record_episodes(x, task, make_policy(), name, episodes, o.record);
    out << "recorded " << r.episodes << " episodes (" << r.goals << " goals): " << r.index.string() << "\n";
  }
  if (!o.log.empty()) {
    const std::int64_t records = write_episode_log(x, task, make_policy(), episodes, o.log);
    out << "logged " << episodes << " episodes as " << records << " vision packets: " << o.log << "\n";
  }
  return 0;
}

namespace {

// A rank other than 0 of `mpirun sslrl train`: it plays its share of every round's episodes
// and of the evaluations; rank 0 holds the run directory, the replay window and the files.
TrainResult train_as_worker(const ExperimentConfig& x, const TrainOptions& o, const Group& group) {
  tasks::ShootTaskConfig training = x.task;
  training.replan_steps = training.train_replan_steps;
  const tasks::ShootTask task(training, /*randomize_worlds=*/true);
  const auto run_with = [&](auto& learner) {
    learner.set_group(&group);
    const StopSignals stop;  // rank 0 decides when to stop; a signal here only waits for it
    const rl::TrainReport report = learner.train();
    if (report.stopped_early) {
      throw Interrupted(StopSignals::signal_number() ? StopSignals::signal_number() : SIGTERM,
                        "stopped after the same round as rank 0, which saved the checkpoint");
    }
    for (const std::string& name : o.eval_worlds) {
      const ExperimentConfig xw = in_world(x, load_world(name));
      const tasks::ShootTask eval_task(xw.task);
      (void)evaluate_learned(xw, eval_task, learner.mlp(), x.test_episodes, x.learner.threads, &group);
      if (o.baseline) (void)evaluate_handcoded(xw, eval_task, x.test_episodes, x.learner.threads, &group);
    }
    TrainResult r;
    r.episodes = learner.episodes_done();
    r.mlp = learner.mlp();
    return r;
  };
  rl::Mlp initial(x.mlp, x.mlp_seed);  // replaced by rank 0's network before the first round
  if (x.algorithm == "q_learning") {
    rl::QLearning<tasks::ShootTask> learner(task, x.learner, std::move(initial));
    return run_with(learner);
  }
  rl::TdValueIteration<tasks::ShootTask> learner(task, x.learner, std::move(initial));
  return run_with(learner);
}

}  // namespace

int run_train(const TrainOptions& o, std::ostream& out) {
  // Every world is read before training starts, so a bad name costs nothing.
  for (const std::string& w : o.eval_worlds) {
    try {
      (void)load_world(w);
    } catch (const InputError& e) {
      std::string m = e.what();
      if (m.rfind("--world:", 0) == 0) m.replace(0, 8, "--eval-worlds:");
      throw InputError(m);
    }
  }
  TrainOptions with_ranks = o;
  with_ranks.group = &dist::Cluster::world();
  if (with_ranks.group->rank() != 0) with_ranks.quiet = true;
  std::ostringstream silent;
  // Rank 0 speaks for the job.
  train_and_evaluate(load_config(o.config, o.variant, load_world(o.world)), with_ranks,
                     with_ranks.group->rank() == 0 ? out : silent);
  return 0;
}

TrainResult train_and_evaluate(ExperimentConfig x, const TrainOptions& o, std::ostream& out) {
  if (o.seed) x.learner.seed = *o.seed;
  if (o.episodes) x.learner.max_episodes = *o.episodes;
  if (o.precision) x.learner.backprop.precision = rl::parse_precision(*o.precision);
  if (o.learner) use_learner(x, *o.learner);
  x.learner.threads = resolve_threads(o.threads);
  const Group* group = o.group && o.group->size() > 1 ? o.group : nullptr;
  if (group && group->rank() != 0) return train_as_worker(x, o, *group);
  const fs::path dir = o.out.empty() ? fs::path("runs") / x.name : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(fmt::format("--out: cannot create the run directory {}: {}", dir.string(), ec.message()));
  }
  const RunDirLock lock(dir);
  remove_stale_temp_files(dir);
  const fs::path model_path = dir / kModelFile;
  const fs::path metrics_path = dir / kMetricsFile;

  // Training draws a world per episode from [randomize] around x's world, and replans every
  // [decision] train_replan_steps.
  tasks::ShootTaskConfig training = x.task;
  training.replan_steps = training.train_replan_steps;
  const tasks::ShootTask task(training, /*randomize_worlds=*/true);
  rl::Mlp initial(x.mlp, x.mlp_seed);
  std::optional<Checkpoint> resumed;
  RunRecord run;
  if (o.resume) {
    if (!fs::exists(model_path)) {
      throw InputError(fmt::format("--resume: {} has no checkpoint ({})", dir.string(), kModelFile));
    }
    resumed = load_checkpoint(model_path, x, metrics_columns());
    const std::int64_t done = resumed->state.episodes;
    if (resumed->run.finished && done >= x.learner.max_episodes) {
      throw InputError(fmt::format("--resume: {} holds a finished run of {} episodes (eval.json written); "
                                   "pass --episodes N above {} to train on, or evaluate it with 'sslrl eval "
                                   "--model {}'",
                                   dir.string(), done, done, model_path.string()));
    }
    if (done > x.learner.max_episodes) {
      throw InputError(fmt::format("--resume: the checkpoint {} has {} episodes, more than this run's budget "
                                   "of {} (--episodes or [learning] episodes)",
                                   model_path.string(), done, x.learner.max_episodes));
    }
    initial = resumed->mlp;
    run = resumed->run;
    run.finished = false;
    if (done == x.learner.max_episodes) out << "checkpoint has all " << done << " episodes; evaluating it\n";
  }
  const std::int64_t start_episode = resumed ? resumed->state.episodes : 0;
  write_text_atomically(dir / kConfigFile, x.text);
  // The checkpoint is the truth: metrics.csv is rewritten from it (a fresh run: the header).
  write_metrics_file(metrics_path, metrics_header(), run.metrics_rows);

  out << x.title << "\n  " << task.num_actions() << " actions, " << task.num_features()
      << " state variables, MLP " << x.mlp.describe() << ", " << x.learner.max_episodes
      << " episodes on " << x.learner.threads << " threads, world " << x.world
      << (task.randomizes_worlds() ? fmt::format(" randomised ({})", randomized_keys(x.task)) : std::string())
      << (start_episode > 0 ? fmt::format(", resuming after episode {}", start_episode) : "")
      << "\n" << std::flush;

  // The same run for either learner (their Learner types differ only in the algorithm).
  const auto run_with = [&](auto& learner) -> TrainResult {
    learner.set_group(group);
    if (resumed) learner.import_state(resumed->state);
    const StopSignals stop;
    ProgressBar bar(!o.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    const double seconds_before = run.seconds;
    auto seconds = [&] {
      return seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    const double cpu_before = run.cpu_seconds - learner.cpu_seconds();
    auto checkpoint = [&](const rl::Mlp& mlp) {
      run.seconds = seconds();
      run.cpu_seconds = cpu_before + learner.cpu_seconds();
      rl::save_model(model_path, mlp, checkpoint_info(x, learner.export_state(), run));
    };
    std::int64_t last_checkpoint = start_episode;
    rl::Callbacks cb;
    cb.on_round = [&](const rl::Progress& p) {
      bar.update(p, start_episode);
      // A checkpoint every 500 episodes bounds what an interruption can lose.
      if (p.episodes - last_checkpoint >= 500) {
        checkpoint(*p.mlp);
        last_checkpoint = p.episodes;
      }
    };
    cb.on_evaluation = [&](const rl::EpisodeStats& s, const rl::Mlp& mlp) {
      bar.evaluation(s, seconds());
      run.metrics_rows.push_back(
          metrics_row(s.after_episodes, learner.samples_collected(), seconds(), s, learner.progress().loss));
      checkpoint(mlp);  // first the truth, then the file derived from it
      write_metrics_file(metrics_path, metrics_header(), run.metrics_rows);
      last_checkpoint = learner.episodes_done();
    };
    cb.stop_requested = [] { return StopSignals::requested(); };
    const auto interrupted = [&](const std::string& what) {
      const int sig = StopSignals::signal_number();
      return Interrupted(sig, fmt::format("interrupted by {} {}; checkpoint {}\nsslrl: continue with: {}", signal_name(sig),
                                          what, model_path.string(), resume_command(x, o, dir)));
    };
    rl::TrainReport report;
    try {
      report = learner.train(cb);
    } catch (const rl::DivergenceError& e) {
      bar.finish();
      // The last finite network, as a plain model: after a diverged round the learner's state
      // is not one a run could continue from (and it would diverge again the same way).
      rl::save_model(model_path, learner.mlp(), model_info(x, learner.episodes_done(), learner.samples_collected()));
      throw std::runtime_error(fmt::format("{} (the last finite network is kept in {})", e.what(), model_path.string()));
    }
    bar.finish();
    checkpoint(learner.mlp());
    if (report.stopped_early) {
      throw interrupted(fmt::format("after episode {} of {}", learner.episodes_done(), x.learner.max_episodes));
    }
    const double train_seconds = seconds();
    const double train_cpu_seconds = cpu_before + learner.cpu_seconds();
    write_text_atomically(dir / kWeightsFile,
                          rl::weights_markdown(learner.mlp(), model_info(x, learner.episodes_done(),
                                                                         learner.samples_collected())));

    out << fmt::format("trained {} episodes ({} samples) in {:.1f} s\n", learner.episodes_done(),
                       learner.samples_collected(), train_seconds);
    if (group) {
      const rl::RoundCosts& c = learner.round_costs();
      const double per = c.rounds > 0 ? 1.0 / static_cast<double>(c.rounds) : 0.0;
      out << fmt::format("  on {} ranks, {} rounds: rank 0's rollouts {:.1f} s, back-propagation {:.1f} s, messages "
                         "{:.1f} s; per round {:.1f} kB of samples gathered, {:.1f} kB of weights broadcast\n",
                         group->size(), c.rounds, c.rollout_seconds, c.train_seconds, c.message_seconds,
                         1e-3 * static_cast<double>(c.bytes_gathered) * per,
                         1e-3 * static_cast<double>(c.bytes_broadcast) * per);
    }
    out << "evaluating on " << x.test_episodes << " test episodes (seed " << x.learner.test_seed
        << ") in the worlds " << fmt::format("{}", fmt::join(o.eval_worlds, ", ")) << "\n";
    const auto stop_if_requested = [&] {
      if (StopSignals::requested()) throw interrupted("after training, during the final evaluation");
    };
    nlohmann::json worlds = nlohmann::json::object();
    TrainResult result;
    for (const std::string& name : o.eval_worlds) {
      stop_if_requested();
      const ExperimentConfig xw = in_world(x, load_world(name));
      const tasks::ShootTask eval_task(xw.task);
      WorldResult wr;
      wr.world = xw.world;
      wr.learned = evaluate_learned(xw, eval_task, learner.mlp(), x.test_episodes, x.learner.threads, group);
      out << fmt::format("{:<10} ", xw.world) << summary_line("learned", wr.learned, task.is_pass()) << "\n";
      nlohmann::json w = {{"learned", nlohmann::json::parse(summary_json(xw, "learned", wr.learned))}};
      if (o.baseline) {
        stop_if_requested();
        wr.handcoded = evaluate_handcoded(xw, eval_task, x.test_episodes, x.learner.threads, group);
        out << fmt::format("{:<10} ", xw.world) << summary_line("handcoded", *wr.handcoded, task.is_pass()) << "\n";
        w["handcoded"] = nlohmann::json::parse(summary_json(xw, "handcoded", *wr.handcoded));
      }
      worlds[xw.world] = std::move(w);
      result.worlds.push_back(std::move(wr));
    }
    stop_if_requested();
    const nlohmann::json eval = {{"worlds", worlds},
                                 {"training", {{"episodes", learner.episodes_done()},
                                               {"samples", learner.samples_collected()},
                                               {"seconds", train_seconds},
                                               {"cpu_seconds", train_cpu_seconds},
                                               {"ranks", group ? group->size() : 1},
                                               {"rounds", learner.round_costs().rounds},
                                               {"rollout_seconds", learner.round_costs().rollout_seconds},
                                               {"train_seconds", learner.round_costs().train_seconds},
                                               {"message_seconds", learner.round_costs().message_seconds},
                                               {"bytes_gathered", learner.round_costs().bytes_gathered},
                                               {"bytes_broadcast", learner.round_costs().bytes_broadcast},
                                               {"algorithm", x.algorithm},
                                               {"seed", x.learner.seed},
                                               {"threads", x.learner.threads},
                                               {"world", x.world},
                                               {"randomized", randomized_keys(x.task)}}}};
    write_text_atomically(dir / kEvalFile, eval.dump(2) + "\n");
    // Finished: a later --resume refuses (nothing is left to do) unless the budget grows.
    run.finished = true;
    run.seconds = train_seconds;
    run.cpu_seconds = train_cpu_seconds;
    rl::save_model(model_path, learner.mlp(), checkpoint_info(x, learner.export_state(), run));
    out << "report: " << (dir / kEvalFile).string() << ", learning curve " << metrics_path.string()
        << ", model " << model_path.string() << "\n";
    result.episodes = learner.episodes_done();
    result.samples = learner.samples_collected();
    result.seconds = train_seconds;
    result.mlp = learner.mlp();
    result.cpu_seconds = run.cpu_seconds;
    return result;
  };
  if (x.algorithm == "q_learning") {
    rl::QLearning<tasks::ShootTask> learner(task, x.learner, std::move(initial), {}, start_episode);
    return run_with(learner);
  }
  rl::TdValueIteration<tasks::ShootTask> learner(task, x.learner, std::move(initial), {}, start_episode);
  return run_with(learner);
}

}  // namespace sslrl::app
