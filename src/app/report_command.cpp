#include "app/option_values.hpp"
#include "app/report_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <map>
#include <set>
#include <sstream>

#include "app/atomic_file.hpp"
#include "app/figures.hpp"
#include "app/run_directory.hpp"
#include "app/scene.hpp"
#include "app/seed_stats.hpp"
#include "app/train_command.hpp"
#include "dist/cluster.hpp"
#include "rl/model_file.hpp"
#include "rl/learned_policy.hpp"
#include "tasks/value_map.hpp"

namespace sslrl::app {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

std::vector<ReportEntry> all_entries() {
  std::vector<ReportEntry> out;
  for (const ShippedExperiment& x : shipped_experiments()) {
    const std::vector<std::string> variants = experiment_variants(x.text, x.stem);
    if (variants.empty()) out.push_back({std::string(x.stem), "", x.text});
    for (const std::string& v : variants) out.push_back({std::string(x.stem), v, x.text});
  }
  return out;
}

// One training run of the report: an experiment, a learner and a training seed, evaluated in
// every report world.
struct LearnerRun {
  std::string learner;
  std::uint64_t seed = 0;
  std::vector<tasks::EvaluationSummary> worlds;  // kReportWorlds, in order
  std::int64_t episodes = 0;
  std::int64_t samples = 0;      // = decisions made while training (one sample each)
  std::int64_t predictions = 0;  // steps of the agent's model in the look-ahead
  double seconds = 0.0;
  // Unknown for a reused run trained by a version that did not record it.
  std::optional<double> cpu_seconds;
  bool reused = false;
  std::string dir;  // relative to the report directory
  rl::Mlp mlp;
};

// What does not depend on a training seed, in every report world.
struct Baselines {
  std::vector<tasks::EvaluationSummary> handcoded;  // the fair baseline
  // The initial network of each learner with its policy: what the shaping reward alone
  // achieves, so that learned - untrained is what learning added.
  std::map<std::string, std::vector<tasks::EvaluationSummary>> untrained;
  std::optional<tasks::EvaluationSummary> simple;  // the first baseline (realistic only)
};

// Everything the report shows of one experiment.
struct Row {
  std::string id;  // the config's name: stem, or stem-variant
  std::string title;
  bool pass = false;
  Baselines base;
  std::vector<LearnerRun> runs;  // by learner, then seed
  double wall_seconds = 0.0;     // this row's share of the report
  std::vector<std::string> figures;  // relative to the report directory
  std::vector<std::string> weights;  // relative paths of the weights tables, one per learner
  std::vector<const LearnerRun*> of(std::string_view learner) const {
    std::vector<const LearnerRun*> out;
    for (const LearnerRun& r : runs) {
      if (r.learner == learner) out.push_back(&r);
    }
    return out;
  }
  // A learner's training figures, means over its seeds (CPU time: over the seeds that recorded it).
  struct Means {
    double episodes = 0, samples = 0, predictions = 0, seconds = 0;
    std::optional<double> cpu_seconds;
    int cpu_runs = 0;  // seeds with a CPU time
    int runs = 0;
    bool reused = false;  // any seed
  };
  Means means(std::string_view learner) const {
    Means m;
    const auto mine = of(learner);
    for (const LearnerRun* run : mine) {
      m.episodes += static_cast<double>(run->episodes);
      m.samples += static_cast<double>(run->samples);
      m.predictions += static_cast<double>(run->predictions);
      if (run->cpu_seconds) {
        m.cpu_seconds = m.cpu_seconds.value_or(0.0) + *run->cpu_seconds;
        ++m.cpu_runs;
      }
      m.seconds += run->seconds;
      m.reused = m.reused || run->reused;
    }
    m.runs = static_cast<int>(mine.size());
    const double k = mine.empty() ? 1.0 : static_cast<double>(mine.size());
    for (double* v : {&m.episodes, &m.samples, &m.predictions, &m.seconds}) *v /= k;
    if (m.cpu_seconds) *m.cpu_seconds /= m.cpu_runs;
    return m;
  }
  std::vector<tasks::EvaluationSummary> rates(std::string_view learner, std::size_t world) const {
    std::vector<tasks::EvaluationSummary> out;
    for (const LearnerRun* r : of(learner)) out.push_back(r->worlds[world]);
    return out;
  }
};

std::size_t world_index(std::string_view w) {
  return static_cast<std::size_t>(std::find(std::begin(kReportWorlds), std::end(kReportWorlds), w) -
                                  std::begin(kReportWorlds));
}

tasks::EvaluationSummary summary_from_json(const nlohmann::json& j, bool pass) {
  tasks::EvaluationSummary s;
  s.episodes = j.at("episodes").get<int>();
  s.successes = j.at("successes").get<int>();
  s.counts[tasks::kGoal] = s.successes;
  const nlohmann::json& f = j.at("failures");
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) {
    s.counts[static_cast<std::size_t>(o)] = f.value(std::string(tasks::outcome_name(o, pass)), 0);
  }
  s.counts[tasks::kNumOutcomes] = f.value("truncated", 0);
  const nlohmann::json& t = j.at("mean_time_to_goal_s");
  s.mean_time_to_goal = t.is_null() ? -1.0 : t.get<double>();
  return s;
}

// Whether the model file in `dir` was written for exactly this config, learner and seed.
bool same_run(const rl::ModelInfo& info, const ExperimentConfig& x) {
  if (!(info.extra.value("config_toml", std::string{}) == x.text && info.extra.value("variant", std::string{}) == x.variant &&
        info.extra.value("world", std::string{}) == x.world && info.algorithm == x.algorithm &&
        info.training_config.is_object() && info.training_config.value("seed", std::uint64_t{0}) == x.learner.seed)) {
    return false;
  }
  // --precision is not in the config's text; a model saved before it existed trained in float64.
  const auto bp = info.training_config.find("backprop");
  const std::string precision = bp != info.training_config.end() && bp->is_object()
                                    ? bp->value("precision", std::string("float64"))
                                    : std::string("float64");
  return precision == rl::to_string(x.learner.backprop.precision);
}

// The run in `dir` if it was trained from exactly this config, learner and seed, in this
// world, to the end.
std::optional<LearnerRun> reusable_run(const fs::path& dir, const ExperimentConfig& x) {
  const fs::path model = dir / "model.sslrl";
  const fs::path eval = dir / "eval.json";
  if (!fs::exists(model) || !fs::exists(eval)) return std::nullopt;
  try {
    rl::LoadedModel m = rl::load_model(model, x.mlp);
    if (!same_run(m.info, x) || m.info.episodes != x.learner.max_episodes) return std::nullopt;
    const auto run = m.info.extra.find("run");
    if (run == m.info.extra.end() || !run->value("finished", false)) return std::nullopt;
    std::ifstream in(eval);
    const nlohmann::json j = nlohmann::json::parse(in);
    LearnerRun r;
    const nlohmann::json& t = j.at("training");
    r.episodes = t.at("episodes").get<std::int64_t>();
    r.samples = t.at("samples").get<std::int64_t>();
    r.seconds = t.at("seconds").get<double>();
    if (t.contains("cpu_seconds")) r.cpu_seconds = t.at("cpu_seconds").get<double>();
    r.reused = true;
    r.mlp = std::move(m.mlp);
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or from another version: train afresh
  }
}

// A checkpoint in `dir` that `train --resume` can continue for this config, learner and seed,
// not yet finished.
bool resumable_run(const fs::path& dir, const ExperimentConfig& x) {
  const fs::path model = dir / "model.sslrl";
  if (!fs::exists(model)) return false;
  try {
    const rl::LoadedModel m = rl::load_model(model, x.mlp);
    if (!m.info.training_state || !same_run(m.info, x) || m.info.episodes > x.learner.max_episodes) return false;
    const auto run = m.info.extra.find("run");
    return run != m.info.extra.end() && run->is_object() && !run->value("finished", true);
  } catch (const std::exception&) {
    return false;  // unreadable or another version: train afresh
  }
}

std::vector<LearningCurvePoint> read_learning_curve(const fs::path& metrics) {
  std::vector<LearningCurvePoint> curve;
  std::ifstream in(metrics);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    if (cols.size() < 8) continue;
    try {
      curve.push_back({std::stod(cols[0]), std::stod(cols[5]), std::stod(cols[6]), std::stod(cols[7])});
    } catch (const std::exception&) {
      continue;
    }
  }
  return curve;
}

std::vector<TrajectoryRecord> record_trajectories(const tasks::ShootTask& task, const rl::Mlp& mlp,
                                                  double gamma, std::span<const std::uint64_t> seeds) {
  std::vector<TrajectoryRecord> out;
  rl::LearnedPolicy<tasks::ShootTask> policy(task, mlp, gamma);
  for (const std::uint64_t seed : seeds) {
    TrajectoryRecord rec;
    tasks::ShootEpisode s = task.reset(seed);
    const int others = s.world().num_robots > 1 ? 1 : 0;
    auto record = [&](const sim::State& w) {
      rec.agent.points.push_back(w.robots[tasks::ShootTask::kAgent].pos);
      rec.ball.points.push_back(w.ball.pos);
      if (others) rec.other.points.push_back(w.robots[tasks::ShootTask::kOther].pos);
    };
    record(s.world());
    const tasks::FrameObserver observer = [&](const sim::State& w, const sim::StepEvents&) { record(w); };
    int decisions = 0;
    while (s.outcome() == tasks::kNone && decisions++ < task.max_world_steps() + 1) {
      task.step(s, policy(task.view(s)), observer);
    }
    rec.label = fmt::format("episode {}: {}", out.size() + 1, task.outcome_name(s.outcome()));
    out.push_back(std::move(rec));
  }
  return out;
}

std::string pct(double r) { return fmt::format("{:.1f}", 100.0 * r); }

// A learner's mean training CPU time per seed: "-" if no seed recorded it, and how many did if
// only some (runs reused from a version that did not record it).
std::string cpu_cell(const Row::Means& m) {
  if (!m.cpu_seconds) return "-";
  if (m.cpu_runs == m.runs) return fmt::format("{:.1f}", *m.cpu_seconds);
  return fmt::format("{:.1f} ({} of {} seeds)", *m.cpu_seconds, m.cpu_runs, m.runs);
}

std::string rate_cell(const tasks::EvaluationSummary& s) {
  const tasks::Interval ci = s.ci95();
  return fmt::format("{}/{} = {}% ({}-{})", s.successes, s.episodes, pct(s.success_rate()), pct(ci.lo), pct(ci.hi));
}


std::string failures_cell(const tasks::EvaluationSummary& s, bool pass) {
  std::string out;
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) {
    if (s.count(o) > 0) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", tasks::outcome_name(o, pass), s.count(o));
  }
  if (s.count(rl::kOutcomeTruncated) > 0) out += fmt::format("{}truncated {}", out.empty() ? "" : ", ", s.count(rl::kOutcomeTruncated));
  return out.empty() ? "none" : out;
}

std::string short_name(std::string_view learner) {
  return learner == "td_value_iteration" ? "TD V(s)" : learner == "q_learning" ? "Q-learning" : std::string(learner);
}

// "97.9 [97.6-98.4] (96.9-98.7)": the mean over seeds, their range and the bootstrap interval
// of the mean; one seed: its rate and Wilson interval.
std::string seeds_cell(std::span<const tasks::EvaluationSummary> runs) {
  if (runs.size() == 1) return rate_cell(runs[0]);
  const SeedSummary s = summarize_seeds(runs);
  return fmt::format("{} [{}-{}] ({}-{})", pct(s.mean), pct(s.min), pct(s.max), pct(s.lo), pct(s.hi));
}

std::string seeds_short(std::span<const tasks::EvaluationSummary> runs) {
  if (runs.size() == 1) return pct(runs[0].success_rate());
  const SeedSummary s = summarize_seeds(runs);
  return fmt::format("{} [{}-{}]", pct(s.mean), pct(s.min), pct(s.max));
}

std::string verdict_cell(const SeedComparison& c) {
  return fmt::format("{} ({:+.1f}, {:+.1f} to {:+.1f})", c.verdict, 100.0 * c.difference, 100.0 * c.lo, 100.0 * c.hi);
}

std::string csv_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// One line per policy, world and training seed (baselines: seed empty).
std::string results_csv(const std::vector<Row>& rows) {
  std::string csv = "experiment,title,world,policy,seed,successes,episodes,rate,ci95_lo,ci95_hi";
  for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) csv += fmt::format(",{}", tasks::outcome_name(o));
  csv += ",truncated,mean_time_to_success_s,training_episodes,training_samples,model_predictions,training_seconds,"
         "training_cpu_seconds,reused\n";
  auto line = [&](const Row& r, std::string_view world, std::string_view policy, const std::string& seed,
                  const tasks::EvaluationSummary& s, const LearnerRun* run) {
    const tasks::Interval ci = s.ci95();
    csv += fmt::format("{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f}", r.id, csv_quote(r.title), world, policy, seed,
                       s.successes, s.episodes, s.success_rate(), ci.lo, ci.hi);
    for (int o = tasks::kGoal + 1; o < tasks::kNumOutcomes; ++o) csv += fmt::format(",{}", s.count(o));
    csv += fmt::format(",{},{:.3f}", s.count(rl::kOutcomeTruncated), s.mean_time_to_goal);
    if (run) {
      csv += fmt::format(",{},{},{},{:.1f},{},{}\n", run->episodes, run->samples, run->predictions, run->seconds,
                         run->cpu_seconds ? fmt::format("{:.1f}", *run->cpu_seconds) : std::string(),
                         run->reused ? "true" : "false");
    } else {
      csv += ",,,,,,\n";
    }
  };
  for (const Row& r : rows) {
    for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
      const std::string_view world = kReportWorlds[w];
      for (const LearnerRun& run : r.runs) line(r, world, run.learner, std::to_string(run.seed), run.worlds[w], &run);
      line(r, world, "handcoded", "", r.base.handcoded[w], nullptr);
      for (const auto& [learner, u] : r.base.untrained) line(r, world, fmt::format("untrained_{}", learner), "", u[w], nullptr);
      if (world == "realistic" && r.base.simple) line(r, world, "handcoded_simple", "", *r.base.simple, nullptr);
    }
  }
  return csv;
}

// One line per experiment, world and learner: the seed statistics and the verdict.
std::string summary_csv(const std::vector<Row>& rows, std::span<const std::string> learners) {
  std::string csv = "experiment,world,learner,seeds,mean,min,max,boot95_lo,boot95_hi,handcoded_rate,"
                    "difference,difference_lo,difference_hi,verdict,untrained_rate,mean_samples,mean_predictions,"
                    "mean_cpu_seconds\n";
  for (const Row& r : rows) {
    for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
      for (const std::string& l : learners) {
        const auto runs = r.rates(l, w);
        if (runs.empty()) continue;
        const SeedSummary s = summarize_seeds(runs);
        const SeedComparison c = compare_seeds(runs, r.base.handcoded[w]);
        const Row::Means m = r.means(l);
        csv += fmt::format("{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.4f},{:.0f},{:.0f},{}\n",
                           r.id, kReportWorlds[w], l, s.seeds, s.mean, s.min, s.max, s.lo, s.hi,
                           r.base.handcoded[w].success_rate(), c.difference, c.lo, c.hi, c.verdict,
                           r.base.untrained.at(l)[w].success_rate(), m.samples, m.predictions,
                           m.cpu_seconds ? fmt::format("{:.1f}", *m.cpu_seconds) : std::string());
      }
    }
  }
  return csv;
}

// The conclusions, counted from the seed comparisons (realistic world, and over all worlds).
std::string conclusions(const std::vector<Row>& rows, std::span<const std::string> learners, int seeds) {
  std::string md = "## Conclusions, from the seed distributions\n\n";
  md += fmt::format("Each learner was trained with {} seed{}; \"better\" and \"worse\" mean that the 95% bootstrap "
                    "interval of (mean over seeds - hand-coded rate) excludes 0, resampling the seeds and every run's "
                    "test outcomes and the baseline's.{}\n\n",
                    seeds, seeds == 1 ? "" : "s",
                    seeds == 1 ? " With one seed the interval carries only the test episodes' chance, not the seed's: "
                                 "run with --seeds 3 or more before drawing conclusions."
                               : "");
  for (const std::string& l : learners) {
    for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
      int better = 0, same = 0, worse = 0;
      std::vector<std::string> better_ids, worse_ids;
      for (const Row& r : rows) {
        const auto runs = r.rates(l, w);
        if (runs.empty()) continue;
        const SeedComparison c = compare_seeds(runs, r.base.handcoded[w]);
        if (c.verdict == "better") {
          ++better;
          better_ids.push_back(r.id);
        } else if (c.verdict == "worse") {
          ++worse;
          worse_ids.push_back(r.id);
        } else {
          ++same;
        }
      }
      md += fmt::format("- {}, {} world: better than the hand-coded baseline in {} of {} experiment runs{}, "
                        "indistinguishable in {}, worse in {}{}.\n",
                        short_name(l), kReportWorlds[w], better, better + same + worse,
                        better_ids.empty() ? "" : fmt::format(" ({})", fmt::join(better_ids, ", ")), same, worse,
                        worse_ids.empty() ? "" : fmt::format(" ({})", fmt::join(worse_ids, ", ")));
    }
  }
  // The thesis' claim: Q(s, a) costs more than V(s). Compared per experiment in the realistic
  // world, where every learner has the same episode budget.
  if (learners.size() >= 2) {
    const std::string& a = learners[0];
    for (std::size_t i = 1; i < learners.size(); ++i) {
      const std::string& b = learners[i];
      int a_better = 0, b_better = 0, same = 0, timed = 0;
      double cpu_a = 0, cpu_b = 0;
      const std::size_t w = world_index("realistic");
      for (const Row& r : rows) {
        const auto ra = r.rates(a, w), rb = r.rates(b, w);
        if (ra.empty() || rb.empty()) continue;
        const SeedComparison c = compare_seed_sets(ra, rb);
        (c.verdict == "better" ? a_better : c.verdict == "worse" ? b_better : same)++;
        // CPU time of the seeds that both learners' runs recorded, seed by seed.
        for (const LearnerRun* x : r.of(a)) {
          for (const LearnerRun* y : r.of(b)) {
            if (x->seed == y->seed && x->cpu_seconds && y->cpu_seconds) {
              cpu_a += *x->cpu_seconds;
              cpu_b += *y->cpu_seconds;
              ++timed;
            }
          }
        }
      }
      md += fmt::format("- {} against {} (realistic, the same episode budget): {} better in {}, {} better in {}, "
                        "indistinguishable in {}; ",
                        short_name(a), short_name(b), short_name(a), a_better, short_name(b), b_better, same);
      md += timed == 0 ? std::string("training CPU time recorded for both at no experiment and seed (models reused from "
                                     "an older version).\n")
                       : fmt::format("training CPU time over the {} experiment-and-seed pairs that recorded it for both: "
                                     "{:.0f} s against {:.0f} s ({:.2f}x).\n",
                                     timed, cpu_a, cpu_b, cpu_a > 0 ? cpu_b / cpu_a : 0.0);
    }
  }
  return md + "\n";
}

std::string results_md(const std::vector<Row>& rows, std::span<const std::string> learners, int seeds,
                       double total_seconds, int threads, rl::Precision precision) {
  std::string md = "# sslrl results\n\n";
  md += fmt::format(
      "Every experiment and variant, trained with {} training seed{} per learner (in the realistic world, with the "
      "world drawn per episode from its [randomize] ranges), then evaluated on its fixed test episodes in three "
      "worlds: ideal (exact vision), realistic (four cameras, noise, latency, misses, occlusion) and grsim (our ball "
      "and robot tuned to grSim's, a world the skill was not trained in). Every policy decides from its tracker's "
      "belief. Learners: {}. \"TD V(s)\": TD value iteration, greedy one-step look-ahead on the agent's own model "
      "(thesis Algorithms 5/8); \"Q-learning\": the same MLP with one output per action, model-free (Algorithm 4); "
      "\"hand-coded\": the fair baseline (hysteresis, 6.5 m/s, the gap the keeper cannot reach); \"untrained\": each "
      "learner's initial network with its policy. A learner's cell is the mean success rate over seeds, [the range "
      "over seeds] and (the 95% bootstrap interval of the mean); with one seed, the rate and its 95% Wilson interval. "
      "Times to success are in seconds of simulated time. Back-propagation in {}{}. Report wall time {:.0f} s on {} "
      "threads.\n\n",
      seeds, seeds == 1 ? "" : "s", fmt::join(learners, ", "), rl::to_string(precision),
      precision == rl::Precision::kFloat64 ? "" : " (--precision; the shipped results are float64's)", total_seconds,
      threads);
  md += conclusions(rows, learners, seeds);
  md += "## Where the skills hold\n\n| experiment |";
  for (const std::string_view w : kReportWorlds) {
    for (const std::string& l : learners) md += fmt::format(" {} {} |", short_name(l), w);
    md += fmt::format(" hand-coded {} |", w);
  }
  md += "\n|---|";
  for (std::size_t i = 0; i < std::size(kReportWorlds) * (learners.size() + 1); ++i) md += "---|";
  md += "\n";
  for (const Row& r : rows) {
    md += fmt::format("| {} |", r.id);
    for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
      for (const std::string& l : learners) md += fmt::format(" {} |", seeds_short(r.rates(l, w)));
      md += fmt::format(" {} |", pct(r.base.handcoded[w].success_rate()));
    }
    md += "\n";
  }
  md += "\n## Every world in detail\n\n";
  md += "| experiment | world | learner | learned | vs hand-coded (difference, 95% interval, points) | per seed | untrained |\n";
  md += "|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
      for (const std::string& l : learners) {
        const auto runs = r.rates(l, w);
        std::string per_seed;
        for (const LearnerRun* run : r.of(l)) {
          per_seed += fmt::format("{}{}: {}", per_seed.empty() ? "" : "<br>", run->seed, rate_cell(run->worlds[w]));
        }
        md += fmt::format("| {} <br>`{}` | {} | {} | {} | {} | {} | {} |\n", r.title, r.id, kReportWorlds[w],
                          short_name(l), seeds_cell(runs), verdict_cell(compare_seeds(runs, r.base.handcoded[w])),
                          per_seed, rate_cell(r.base.untrained.at(l)[w]));
      }
      const tasks::EvaluationSummary& h = r.base.handcoded[w];
      const LearnerRun* first = r.runs.empty() ? nullptr : &r.runs.front();
      md += fmt::format("| {} <br>`{}` | {} | hand-coded | {} | - | - | - |\n", r.title, r.id, kReportWorlds[w],
                        rate_cell(h));
      md += fmt::format("| | | failures | hand-coded: {}{} | | | |\n", failures_cell(h, r.pass),
                        first ? fmt::format("; {} seed {}: {}", short_name(first->learner), first->seed,
                                            failures_cell(first->worlds[w], r.pass))
                              : std::string());
    }
  }
  md += "\n## What each learner cost\n\n";
  md += "Per training seed (means over seeds). A decision is one sample; TD value iteration's look-ahead steps the "
        "agent's model once per action at every decision (model predictions), Q-learning steps nothing but trains an "
        "output per action. CPU time is that of the learner's threads during training.\n\n";
  md += "| experiment | learner | episodes | decisions (samples) | model predictions | CPU s | wall s |\n|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    for (const std::string& l : learners) {
      if (r.of(l).empty()) continue;
      const Row::Means m = r.means(l);
      md += fmt::format("| {} | {} | {:.0f} | {:.0f} | {:.0f} | {} | {:.1f}{} |\n", r.id, short_name(l), m.episodes,
                        m.samples, m.predictions, cpu_cell(m), m.seconds, m.reused ? " (reused)" : "");
    }
  }
  md += "\n## The first baseline\n\n| experiment | first hand-coded baseline (5 m/s, no hysteresis), realistic |\n|---|---|\n";
  for (const Row& r : rows) md += fmt::format("| {} | {} |\n", r.id, r.base.simple ? rate_cell(*r.base.simple) : std::string("-"));
  md += "\nFigures per experiment are in `figures/` (learning curve, V(s), trajectories and outcomes in the realistic "
        "world, from the first learner's first seed), the learned weights in `weights/`, every run in "
        "`runs/<experiment>/<learner>/seed-<n>/`, one line per policy, world and seed in `results.csv`, the seed "
        "statistics in `summary.csv`, and everything on one page in `index.html`.\n";
  return md;
}

std::string html_escape(std::string_view s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string index_html(const std::vector<Row>& rows, std::span<const std::string> learners, int seeds,
                       double total_seconds, int threads, bool summary_figure) {
  std::string h = R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>sslrl results</title>
<style>
body{font-family:sans-serif;margin:2em;max-width:1300px;color:#222}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:4px 6px;vertical-align:top}
th{background:#f0f0f0}.better{color:#080;font-weight:bold}.worse{color:#b00;font-weight:bold}
figure{display:inline-block;margin:6px}img{max-width:620px;border:1px solid #ddd}
section{margin-top:2em;border-top:2px solid #ddd}
</style></head><body>
<h1>sslrl results</h1>
)";
  h += fmt::format("<p>Learned skills ({}; {} training seed{} each, trained in the realistic world with randomised "
                   "physics) against the fair hand-coded baseline on the same fixed test episodes, in the ideal, "
                   "realistic and grsim worlds. A learner's cell: the mean success rate over seeds, [the range], (the "
                   "95% bootstrap interval of the mean); \"vs hand-coded\" compares the seed distribution with the "
                   "baseline. Report wall time {:.0f} s on {} threads. The same tables are in "
                   "<a href=\"results.md\">results.md</a>, <a href=\"results.csv\">results.csv</a> (every run) and "
                   "<a href=\"summary.csv\">summary.csv</a> (seed statistics). <em>untrained</em> is the learner's "
                   "initial network: what the shaping reward alone achieves.</p>\n",
                   fmt::join(learners, ", "), seeds, seeds == 1 ? "" : "s", total_seconds, threads);
  if (summary_figure) h += "<figure><img src=\"figures/success_rates.svg\" alt=\"success rates\"></figure>\n";
  h += "<table><tr><th>experiment</th><th>world</th><th>learner</th><th>learned</th><th>vs hand-coded</th>"
       "<th>hand-coded</th><th>untrained</th><th>training per seed</th></tr>\n";
  for (const Row& r : rows) {
    for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
      for (const std::string& l : learners) {
        const auto runs = r.rates(l, w);
        if (runs.empty()) continue;
        const SeedComparison c = compare_seeds(runs, r.base.handcoded[w]);
        const Row::Means m = r.means(l);
        h += fmt::format("<tr><td><a href=\"#{0}\">{1}</a></td><td>{2}</td><td>{3}</td><td>{4}</td>"
                         "<td class=\"{5}\">{6}</td><td>{7}</td><td>{8}</td><td>{9:.0f} episodes, {10} CPU s</td></tr>\n",
                         r.id, html_escape(r.title), kReportWorlds[w], short_name(l), seeds_cell(runs), c.verdict,
                         verdict_cell(c), rate_cell(r.base.handcoded[w]), rate_cell(r.base.untrained.at(l)[w]), m.episodes,
                         cpu_cell(m));
      }
    }
  }
  h += "</table>\n";
  for (const Row& r : rows) {
    std::string links;
    for (const std::string& wt : r.weights) links += fmt::format(" · <a href=\"{0}\">{0}</a>", wt);
    for (const LearnerRun& run : r.runs) {
      links += fmt::format(" · <a href=\"{0}/metrics.csv\">{1} seed {2}</a>", run.dir, short_name(run.learner), run.seed);
    }
    h += fmt::format("<section id=\"{0}\"><h2>{1}</h2><p><code>{0}</code>{2}</p>\n", r.id, html_escape(r.title), links);
    for (const std::string& f : r.figures) h += fmt::format("<figure><img src=\"{0}\" alt=\"{0}\"></figure>\n", f);
    h += "</section>\n";
  }
  h += "</body></html>\n";
  return h;
}

void write_text(const fs::path& path, std::string_view text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace

std::vector<ReportEntry> select_experiments(const std::string& list) {
  const std::vector<ReportEntry> all = all_entries();
  if (trim(list).empty()) return all;
  std::set<std::pair<std::string, std::string>> wanted;
  std::stringstream ss(list);
  for (std::string token; std::getline(ss, token, ',');) {
    token = trim(token);
    if (token.empty()) continue;
    std::string name = token, variant;
    if (const auto colon = token.find(':'); colon != std::string::npos) {
      name = trim(token.substr(0, colon));
      variant = trim(token.substr(colon + 1));
    }
    bool found = false;
    for (const ReportEntry& e : all) {
      const bool stem_match = e.stem == name || e.stem.rfind(name + "_", 0) == 0;
      if (!stem_match || (!variant.empty() && e.variant != variant)) continue;
      wanted.insert({e.stem, e.variant});
      found = true;
    }
    if (!found) {
      std::set<std::string> names;
      for (const ReportEntry& e : all) names.insert(e.variant.empty() ? e.stem : e.stem + ":" + e.variant);
      throw InputError(fmt::format("--experiments: no shipped experiment matches '{}'; shipped: {}", token,
                                   fmt::join(names, ", ")));
    }
  }
  std::vector<ReportEntry> out;
  for (const ReportEntry& e : all) {
    if (wanted.count({e.stem, e.variant})) out.push_back(e);
  }
  return out;
}

CLI::App* add_report_command(CLI::App& app, ReportOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Train (or reuse the models in DIR) every shipped experiment and variant with each learner and K "
      "training seeds, evaluate them and the baselines on the test episodes, and write DIR/results.md, "
      "results.csv, summary.csv, figures/ (gnuplot SVG), weights/ and index.html; under mpirun the "
      "training runs are spread over the ranks (docs/scaling.md)");
  cmd->add_option("--experiments", o.experiments,
                  "Comma list: exp5, exp5_competitive_keeper or exp5:delay_50ms (default: all)");
  cmd->add_option("--out", o.out, "Report directory (default: report)");
  cmd->add_option("--seeds", o.seeds,
                  "Training seeds per experiment and learner: the config's seed and the next K-1 (default 1)")
      ->check(integer_in(1, 100));
  cmd->add_option("--learners", o.learners,
                  "Comma list of learners: td_value_iteration, q_learning (default: both)");
  cmd->add_option("--episodes", o.episodes, "Training episodes of every experiment (overrides the configs)")
      ->check(integer_in(1, 100000000));
  cmd->add_option("--precision", o.precision,
                  "Back-propagation arithmetic of every training run: float64 (the default) or float32 "
                  "(docs/learning.md); a model trained in the other is not reused")
      ->check(CLI::IsMember({"float64", "float32"}));
  cmd->add_option("--test-episodes", o.test_episodes, "Test episodes (overrides the configs' 500)")
      ->check(integer_in(1, 1000000));
  cmd->add_option("--trajectories", o.trajectories, "Test episodes drawn in each trajectory figure")
      ->check(integer_in(0, 12));
  cmd->add_option("--threads", o.threads, "Threads (of each rank under mpirun); 0 = all cores")->check(integer_in(0, 256));
  cmd->add_option("--jobs", o.jobs,
                  "Training runs at once, sharing the threads; 0 = one per thread (results do not depend on it)")
      ->check(integer_in(0, 64));
  cmd->add_flag("--retrain", o.retrain, "Train afresh even where DIR has a finished model of the same config");
  cmd->add_flag("--resume", o.resume,
                "Continue the report in DIR (finished runs are reused, interrupted ones resume from their "
                "checkpoints, as on any rerun); refused if DIR holds no runs");
  cmd->add_flag("!--no-figures", o.figures, "Skip the figures (no gnuplot needed)");
  cmd->add_flag("--quiet", o.quiet, "No progress output");
  return cmd;
}

std::vector<std::string> select_learners(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string token; std::getline(ss, token, ',');) {
    token = trim(token);
    if (token.empty()) continue;
    if (std::find(std::begin(kLearners), std::end(kLearners), token) == std::end(kLearners)) {
      throw InputError(fmt::format("--learners: unknown learner '{}'; allowed: {}", token, fmt::join(kLearners, ", ")));
    }
    if (std::find(out.begin(), out.end(), token) == out.end()) out.push_back(token);
  }
  if (out.empty()) throw InputError(fmt::format("--learners: empty; allowed: {}", fmt::join(kLearners, ", ")));
  return out;
}

namespace {

// A piece of the report's work: one training run, or the baselines of one experiment.
struct Unit {
  std::size_t entry = 0;
  bool train = false;
  std::string learner;     // train
  std::uint64_t seed = 0;  // train
  double cost = 0.0;       // an estimate, to balance the ranks (larger first)
};

nlohmann::json summary_to_json(const ExperimentConfig& x, const tasks::EvaluationSummary& s) {
  return nlohmann::json::parse(summary_json(x, "", s));
}

}  // namespace

int run_report(const ReportOptions& o, std::ostream& out) {
  const std::vector<ReportEntry> entries = select_experiments(o.experiments);
  const std::vector<std::string> learners = select_learners(o.learners);
  const dist::Cluster& cluster = dist::Cluster::world();
  const bool root = cluster.rank() == 0;
  const fs::path dir(o.out);
  if (o.resume && !fs::is_directory(dir / "runs")) {
    throw InputError(fmt::format("--resume: {} holds no report runs to continue (no {}); start it without --resume",
                                 dir.string(), (dir / "runs").string()));
  }
  std::error_code ec;
  fs::create_directories(dir / "runs", ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(fmt::format("--out: cannot create the report directory {}: {}", dir.string(), ec.message()));
  }
  if (root && o.figures && gnuplot_version().empty()) {
    throw std::runtime_error("report: gnuplot is needed for the figures and cannot be run; install it "
                             "(apt-get install gnuplot-nox) or pass --no-figures");
  }
  fs::create_directories(dir / "figures");
  fs::create_directories(dir / "weights");
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto t0 = Clock::now();
  std::mutex say_mutex;
  auto say = [&](const std::string& line) {
    if (o.quiet) return;
    const std::lock_guard lock(say_mutex);
    out << (cluster.size() > 1 ? fmt::format("[rank {}] ", cluster.rank()) : std::string()) << line << "\n" << std::flush;
  };

  // The skills train in the realistic world and are evaluated in every report world.
  const WorldPreset train_world = load_world(std::string(kDefaultWorld));
  std::map<std::string, WorldPreset> worlds;
  for (const std::string_view w : kReportWorlds) worlds.emplace(std::string(w), load_world(std::string(w)));
  std::vector<ExperimentConfig> configs;
  for (const ReportEntry& e : entries) {
    ExperimentConfig x = parse_experiment(e.text, fmt::format("experiments/{}.toml", e.stem), e.variant, &train_world);
    if (o.episodes) x.learner.max_episodes = *o.episodes;
    if (o.precision) x.learner.backprop.precision = rl::parse_precision(*o.precision);
    if (o.test_episodes) {
      x.test_episodes = *o.test_episodes;
      x.learner.test_episodes = std::min(x.learner.test_episodes, *o.test_episodes);
    }
    configs.push_back(std::move(x));
  }
  // Every training run, then every experiment's baselines.
  std::vector<Unit> units;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const tasks::ShootTask task(configs[k].task);
    const double episodes = static_cast<double>(configs[k].learner.max_episodes);
    for (const std::string& l : learners) {
      for (int i = 0; i < o.seeds; ++i) {
        // TD's decisions cost a look-ahead over every action; Q-learning's back-propagation
        // trains an output per action.
        units.push_back({k, true, l, configs[k].learner.seed + static_cast<std::uint64_t>(i),
                         episodes * (l == "q_learning" ? 1.5 * task.num_actions() : 1.0 * task.num_actions())});
      }
    }
  }
  for (std::size_t k = 0; k < configs.size(); ++k) {
    units.push_back({k, false, {}, 0, 3.0 * configs[k].test_episodes * (2.0 + static_cast<double>(learners.size()))});
  }
  const std::vector<int> owner = dist::assign_by_cost(units, cluster.size(), [](const Unit& u) { return u.cost; });
  std::vector<std::size_t> mine;
  for (std::size_t u = 0; u < units.size(); ++u) {
    if (owner[u] == cluster.rank()) mine.push_back(u);
  }
  // Larger first, so that the last runs to finish are short ones.
  std::stable_sort(mine.begin(), mine.end(), [&](std::size_t a, std::size_t b) { return units[a].cost > units[b].cost; });
  const int jobs = std::clamp(o.jobs > 0 ? o.jobs : threads, 1, std::max(1, static_cast<int>(mine.size())));
  const int threads_per_job = std::max(1, threads / jobs);
  say(fmt::format("sslrl report: {} experiment runs x {} learner{} x {} seed{} into {}; {} units{}, {} at a time",
                  entries.size(), learners.size(), learners.size() == 1 ? "" : "s", o.seeds, o.seeds == 1 ? "" : "s",
                  dir.string(), mine.size(), cluster.size() > 1 ? fmt::format(" of {} on this rank", units.size()) : "",
                  jobs));

  auto run_dir_of = [&](const Unit& u) {
    return fs::path("runs") / configs[u.entry].name / u.learner / fmt::format("seed-{}", u.seed);
  };
  std::atomic<int> done{0};
  auto execute = [&](std::size_t ui) -> nlohmann::json {
    const Unit& u = units[ui];
    const auto u_t0 = Clock::now();
    ExperimentConfig x = configs[u.entry];
    x.learner.threads = threads_per_job;
    const std::string tag = u.train ? fmt::format("[{}/{}] {} {} seed {}", ui + 1, units.size(), x.name, u.learner, u.seed)
                                    : fmt::format("[{}/{}] {} baselines", ui + 1, units.size(), x.name);
    nlohmann::json j = {{"unit", ui}};
    if (!u.train) {
      say(fmt::format("{}: evaluating the hand-coded baselines and the untrained networks ...", tag));
      nlohmann::json hand = nlohmann::json::object(), untrained = nlohmann::json::object();
      for (const std::string_view w : kReportWorlds) {
        const ExperimentConfig xw = in_world(x, worlds.at(std::string(w)));
        const tasks::ShootTask tw(xw.task);
        hand[std::string(w)] = summary_to_json(xw, evaluate_handcoded(xw, tw, x.test_episodes, threads_per_job));
        for (const std::string& l : learners) {
          ExperimentConfig xl = xw;
          use_learner(xl, l);
          untrained[l][std::string(w)] =
              summary_to_json(xl, evaluate_learned(xl, tw, rl::Mlp(xl.mlp, xl.mlp_seed), x.test_episodes, threads_per_job));
        }
        if (w == "realistic") {
          j["simple"] = summary_to_json(xw, evaluate_handcoded_simple(xw, tw, x.test_episodes, threads_per_job));
        }
      }
      j["handcoded"] = std::move(hand);
      j["untrained"] = std::move(untrained);
    } else {
      use_learner(x, u.learner);
      x.learner.seed = u.seed;
      const fs::path run_dir = dir / run_dir_of(u);
      std::optional<LearnerRun> reused = o.retrain ? std::nullopt : reusable_run(run_dir, x);
      LearnerRun run;
      if (reused) {
        run = std::move(*reused);
        say(fmt::format("{}: reusing the model in {}", tag, run_dir.string()));
        // The model is reused, its results are not: they are what this code does with it (the
        // policies, the worlds or the judge may have changed since it was trained).
        for (const std::string_view w : kReportWorlds) {
          const ExperimentConfig xw = in_world(x, worlds.at(std::string(w)));
          run.worlds.push_back(evaluate_learned(xw, tasks::ShootTask(xw.task), run.mlp, x.test_episodes, threads_per_job));
        }
      } else {
        const tasks::ShootTask task(x.task);
        say(fmt::format("{}: training {} episodes ({} actions, {} state variables) ...", tag, x.learner.max_episodes,
                        task.num_actions(), task.num_features()));
        TrainOptions to;
        to.out = run_dir.string();
        to.threads = threads_per_job;
        to.baseline = false;  // the baselines are a unit of their own
        // An interrupted run of this config continues from its checkpoint.
        to.resume = !o.retrain && resumable_run(run_dir, x);
        if (to.resume) say(fmt::format("{}: resuming from the checkpoint in {}", tag, run_dir.string()));
        to.quiet = true;  // progress bars of parallel runs would interleave
        to.eval_worlds.assign(std::begin(kReportWorlds), std::end(kReportWorlds));
        std::ostringstream log;
        TrainResult r = train_and_evaluate(x, to, log);
        write_text(run_dir / "train.log", log.str());
        for (const WorldResult& wr : r.worlds) run.worlds.push_back(wr.learned);
        run.episodes = r.episodes;
        run.samples = r.samples;
        run.seconds = r.seconds;
        run.cpu_seconds = r.cpu_seconds;
        run.mlp = std::move(r.mlp);
      }
      const tasks::ShootTask task(x.task);
      run.predictions = x.algorithm == "q_learning" ? 0 : run.samples * task.num_actions();
      nlohmann::json jw = nlohmann::json::object();
      for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
        jw[std::string(kReportWorlds[w])] = summary_to_json(x, run.worlds[w]);
      }
      j["worlds"] = std::move(jw);
      j["episodes"] = run.episodes;
      j["samples"] = run.samples;
      j["predictions"] = run.predictions;
      j["seconds"] = run.seconds;
      j["cpu_seconds"] = run.cpu_seconds ? nlohmann::json(*run.cpu_seconds) : nlohmann::json(nullptr);
      j["reused"] = run.reused;
      j["model"] = nlohmann::json::binary(
          [&] { const auto b = rl::encode_model(run.mlp); return std::vector<std::uint8_t>(
              reinterpret_cast<const std::uint8_t*>(b.data()), reinterpret_cast<const std::uint8_t*>(b.data()) + b.size()); }());
      std::string line;
      for (std::size_t w = 0; w < std::size(kReportWorlds); ++w) {
        line += fmt::format("{}{} {}", line.empty() ? "" : ", ", kReportWorlds[w], pct(run.worlds[w].success_rate()));
      }
      say(fmt::format("{}: {}; {:.0f} s", tag, line, seconds_since(u_t0)));
    }
    j["wall_seconds"] = seconds_since(u_t0);
    ++done;
    return j;
  };

  // This rank's units, `jobs` at a time.
  std::vector<nlohmann::json> results(units.size());
  {
    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(jobs));
    std::atomic<bool> failed{false};
    // Ctrl-C: every running training stops after its round and saves a checkpoint; no new one
    // starts; a second Ctrl-C ends the process at once (run_directory.hpp).
    const StopSignals stop;
    auto worker = [&](int w) {
      try {
        for (std::size_t k; !failed && !StopSignals::requested() && (k = next++) < mine.size();) {
          results[mine[k]] = execute(mine[k]);
        }
      } catch (const Interrupted&) {
        // Reported once for the whole report below.
      } catch (...) {
        errors[static_cast<std::size_t>(w)] = std::current_exception();
        failed = true;
      }
    };
    {
      std::vector<std::jthread> workers;
      for (int w = 1; w < jobs; ++w) workers.emplace_back(worker, w);
      worker(0);
    }
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    if (StopSignals::requested()) {
      const int sig = StopSignals::signal_number();
      throw Interrupted(sig, fmt::format("report interrupted by {}: {} of {} units done{}, the running training runs "
                                         "saved checkpoints in {}\nsslrl: run the same command again (or with --resume) "
                                         "to continue (finished runs are reused, interrupted ones resume)",
                                         signal_name(sig), done.load(), mine.size(),
                                         cluster.size() > 1 ? fmt::format(" on rank {}", cluster.rank()) : "",
                                         (dir / "runs").string()));
    }
  }
  // Rank 0 collects every rank's results.
  if (cluster.size() > 1) {
    std::vector<std::vector<std::uint8_t>> sent;
    if (!root) {
      nlohmann::json batch = nlohmann::json::array();
      for (const std::size_t u : mine) batch.push_back(std::move(results[u]));
      cluster.gather_to_root(nlohmann::json::to_cbor(batch));
      say(fmt::format("sent {} results to rank 0", mine.size()));
      return 0;
    }
    for (std::vector<std::uint8_t>& bytes : cluster.gather_to_root(nlohmann::json::to_cbor(nlohmann::json::array()))) {
      if (bytes.empty()) continue;
      for (nlohmann::json& j : nlohmann::json::from_cbor(bytes)) {
        const auto u = j.at("unit").get<std::size_t>();
        results.at(u) = std::move(j);
      }
    }
  }

  // Rank 0: the rows, in shipped order.
  std::vector<Row> rows(configs.size());
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const ExperimentConfig& x = configs[k];
    const tasks::ShootTask task(x.task);
    rows[k].id = x.name;
    rows[k].title = x.title;
    rows[k].pass = task.is_pass();
  }
  for (std::size_t ui = 0; ui < units.size(); ++ui) {
    const Unit& u = units[ui];
    const nlohmann::json& j = results[ui];
    if (j.is_null()) throw std::runtime_error(fmt::format("report: no result for unit {} (of {})", ui + 1, units.size()));
    Row& row = rows[u.entry];
    row.wall_seconds += j.at("wall_seconds").get<double>();
    if (!u.train) {
      for (const std::string_view w : kReportWorlds) {
        row.base.handcoded.push_back(summary_from_json(j.at("handcoded").at(std::string(w)), row.pass));
        for (const std::string& l : learners) {
          row.base.untrained[l].push_back(summary_from_json(j.at("untrained").at(l).at(std::string(w)), row.pass));
        }
      }
      row.base.simple = summary_from_json(j.at("simple"), row.pass);
      continue;
    }
    LearnerRun run;
    run.learner = u.learner;
    run.seed = u.seed;
    for (const std::string_view w : kReportWorlds) run.worlds.push_back(summary_from_json(j.at("worlds").at(std::string(w)), row.pass));
    run.episodes = j.at("episodes").get<std::int64_t>();
    run.samples = j.at("samples").get<std::int64_t>();
    run.predictions = j.at("predictions").get<std::int64_t>();
    run.seconds = j.at("seconds").get<double>();
    if (!j.at("cpu_seconds").is_null()) run.cpu_seconds = j.at("cpu_seconds").get<double>();
    run.reused = j.at("reused").get<bool>();
    run.dir = run_dir_of(u).generic_string();
    const auto& bin = j.at("model").get_binary();
    run.mlp = rl::decode_model(std::as_bytes(std::span(bin.data(), bin.size())), run.dir).mlp;
    row.runs.push_back(std::move(run));
  }

  for (std::size_t k = 0; k < configs.size(); ++k) {
    Row& row = rows[k];
    const ExperimentConfig& x0 = configs[k];
    // Weights (Appendix B): every learner's first seed.
    for (const std::string& l : learners) {
      const auto runs = row.of(l);
      if (runs.empty()) continue;
      ExperimentConfig x = x0;
      use_learner(x, l);
      const tasks::ShootTask task(x.task);
      rl::ModelInfo info;
      info.feature_names = task.feature_names();
      info.algorithm = l;
      info.episodes = runs[0]->episodes;
      info.samples = runs[0]->samples;
      info.extra = {{"experiment", x.name}, {"seed", runs[0]->seed}};
      row.weights.push_back(fmt::format("weights/{}{}.md", x.name, l == learners[0] ? "" : "-" + l));
      write_text(dir / row.weights.back(), fmt::format("# {}: {}, seed {}\n\n", x.title, l, runs[0]->seed) +
                                               rl::weights_markdown(runs[0]->mlp, info));
    }
    const std::size_t rw = world_index("realistic");
    const LearnerRun* shown = row.runs.empty() ? nullptr : &row.runs.front();
    if (!o.figures || !shown) continue;
    ExperimentConfig x = x0;
    use_learner(x, shown->learner);
    const tasks::ShootTask task(x.task);
    const fs::path fig_dir = dir / "figures";
    auto rel = [&](const fs::path& p) { return fs::relative(p, dir).generic_string(); };
    const std::string who = fmt::format("{}, seed {}", short_name(shown->learner), shown->seed);
    row.figures.push_back(rel(plot_learning_curve(fig_dir, x.name + "_learning", x.title + ": learning curve (" + who + ")",
                                                  read_learning_curve(dir / shown->dir / "metrics.csv"),
                                                  row.base.handcoded[rw].success_rate())));
    const auto seeds = rl::test_episode_seeds(x.learner.test_seed, std::max(1, o.trajectories));
    if (x.algorithm == "td_value_iteration") {
      // V(s) over the field for the agent facing along the ball-target line, at the first
      // test episode's start as the agent sees it (the ball, keeper or receiver there).
      tasks::ShootPlan base = task.plan(task.view(task.reset(seeds[0])));
      const sim::Vec2 line = base.target - base.world.ball.pos;
      base.world.robots[tasks::ShootTask::kAgent].heading = std::atan2(line.y, line.x);
      const tasks::ValueMap map =
          tasks::value_map(task, shown->mlp, base, {.nx = 81, .ny = 55, .vary = tasks::ValueMapVary::agent});
      std::vector<sim::Vec2> others;
      if (base.world.num_robots > 1) others.push_back(base.world.robots[tasks::ShootTask::kOther].pos);
      row.figures.push_back(rel(plot_value_map(fig_dir, x.name + "_value", x.title + ": V(s) by agent position (" + who + ")",
                                               task.model(), map, base.world.ball.pos, base.target,
                                               line / sim::norm(line), others)));
    }
    if (o.trajectories > 0) {
      const auto traj = record_trajectories(task, shown->mlp, x.learner.gamma,
                                            std::span(seeds).first(static_cast<std::size_t>(o.trajectories)));
      row.figures.push_back(rel(plot_trajectories(fig_dir, x.name + "_trajectories",
                                                  x.title + ": learned policy, first test episodes (realistic, " + who + ")",
                                                  task.model(), traj)));
    }
    OutcomeBars bars;
    for (int oc = tasks::kGoal; oc < tasks::kNumOutcomes; ++oc) {
      bars.categories.emplace_back(task.outcome_name(oc));
      bars.learned.push_back(shown->worlds[rw].count(oc));
      bars.handcoded.push_back(row.base.handcoded[rw].count(oc));
    }
    row.figures.push_back(rel(plot_outcomes(fig_dir, x.name + "_outcomes", x.title + ": outcomes (realistic, " + who + ")", bars)));
  }

  if (o.figures && !rows.empty()) {
    std::vector<SuccessBar> bars;
    const std::size_t rw = world_index("realistic");
    for (const Row& r : rows) {
      const auto runs = r.rates(learners[0], rw);
      if (runs.empty()) continue;
      const SeedSummary a = summarize_seeds(runs);
      const tasks::Interval b = r.base.handcoded[rw].ci95();
      bars.push_back({r.id, a.mean, a.lo, a.hi, r.base.handcoded[rw].success_rate(), b.lo, b.hi,
                      r.base.untrained.at(learners[0])[rw].success_rate()});
    }
    plot_success_rates(dir / "figures", "success_rates", bars);
  }
  const double total = seconds_since(t0);
  const int all_threads = threads * cluster.size();
  write_text(dir / "results.csv", results_csv(rows));
  write_text(dir / "summary.csv", summary_csv(rows, learners));
  const rl::Precision precision = o.precision ? rl::parse_precision(*o.precision) : rl::Precision::kFloat64;
  write_text(dir / "results.md", results_md(rows, learners, o.seeds, total, all_threads, precision));
  write_text(dir / "index.html", index_html(rows, learners, o.seeds, total, all_threads, o.figures && !rows.empty()));
  say(fmt::format("report written in {:.0f} s: {} (table: {}, {})", total, (dir / "index.html").string(),
                  (dir / "results.md").string(), (dir / "results.csv").string()));
  return 0;
}

}  // namespace sslrl::app
