#pragma once
// The episodic batch learner shared by TD value iteration, Q-learning and TD(0) policy
// evaluation. Training proceeds in rounds:
//
//   1. rollouts: episodes_per_round episodes run in parallel on the thread pool, all with the
//      same frozen network; each step produces one training sample (features(s), target);
//   2. merge: the episodes' samples are appended to the replay window in episode order;
//   3. training: config.backprop.epochs passes of back-propagation over the replay window
//      with the learning rate eta_n of the episode count n, each gradient spread over the
//      pool in fixed chunks of rows (rl::Backprop);
//   4. every eval_every_episodes, a greedy evaluation on the fixed test episodes.
//
// Determinism. Training episode i draws its start state from env.reset(training_episode_seed
// (seed, i)) and its exploration from Rng(derive_seed(seed, kExploreStream, i)); epsilon is
// epsilon.at(i). Because of the frozen weights, the episode-order merge and gradients summed
// over fixed chunks in chunk order, a run is bit-identical for a given config whatever
// config.threads is (on one machine and build: Eigen picks kernels by CPU features and
// matrix size).
//
// An Algorithm plugged into Learner<E, Algorithm> provides (see td_value_iteration.hpp,
// q_learning.hpp, td_evaluation.hpp):
//   static constexpr std::string_view kName;
//   int num_outputs(const E&) const;      // 1 for V(s), |A| for Q(s, .)
//   bool masked() const;                  // samples carry an output mask
//   Worker make_worker(const E&) const;   // per-thread buffers (type Algorithm::Worker)
//   void begin_episode(Worker&) const;
//   Transition step(const E&, const Mlp&, Worker&, Episode& e, const StepContext&,
//                   SampleSink&) const;   // one decision: the world plays it, one sample
//   Policy make_greedy_policy(const E&, const Mlp&, double gamma) const;  // for evaluation

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/bytes.hpp"
#include "common/group.hpp"
#include "rl/backprop.hpp"
#include "rl/environment.hpp"
#include "rl/mlp.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/rng.hpp"
#include "rl/thread_pool.hpp"

namespace sslrl::rl {

// Streams of derive_seed (rng.hpp): one per purpose so they never share numbers.
inline constexpr std::uint64_t kEnvStream = 1;      // training start states
inline constexpr std::uint64_t kExploreStream = 2;  // epsilon-greedy draws, stochastic policies
inline constexpr std::uint64_t kTrainStream = 3;    // back-propagation shuffles, per round
inline constexpr std::uint64_t kTestStream = 4;     // test episode start states

// Epsilon of epsilon-greedy for training episode i: linear from `start` (episode 0) to `end`
// (episode decay_episodes), then constant `end`; decay_episodes <= 0 gives `end` throughout.
// The thesis decays exploration over episodes; the linear form and the defaults are ours.
struct EpsilonSchedule {
  double start = 0.3;
  double end = 0.05;
  double decay_episodes = 2000.0;
  double at(std::int64_t episode) const;
};

struct LearnerConfig {
  double gamma = 0.9;  // discount rate, [0, 1]
  EpsilonSchedule epsilon;
  LearningRateSchedule eta;           // eta_n over training episodes (backprop.hpp)
  BackpropConfig backprop;            // mode, epochs per training round, ...
  int episodes_per_round = 10;        // K: episodes between training rounds
  int replay_window = 20000;          // M: training uses the last M samples
  std::int64_t max_episodes = 10000;  // training budget
  int max_steps_per_episode = 1000;   // learner's safety cap; the task's own timeout should
                                      // normally end episodes first (outcome kOutcomeTruncated)
  int threads = 1;                    // rollout/evaluation threads; 0 = all cores
  std::uint64_t seed = 1;             // run seed
  std::uint64_t test_seed = 2015;     // fixed test episodes, shared with baselines
  int test_episodes = 100;            // 0 = no evaluation
  std::int64_t eval_every_episodes = 500;  // 0 = evaluate only at the end

  // Throws std::invalid_argument naming the field and the allowed range.
  void validate() const;
};

// JSON form (training metadata in model files; string enums). from_json starts from the
// defaults, reads the keys present and rejects unknown keys, naming them.
void to_json(nlohmann::json& j, const LearnerConfig& c);
void from_json(const nlohmann::json& j, LearnerConfig& c);

// Start-state seeds of the fixed test episodes: the same list for every learner and for the
// hand-coded baselines, so success rates are compared on identical starts.
std::vector<std::uint64_t> test_episode_seeds(std::uint64_t test_seed, int count);
constexpr std::uint64_t training_episode_seed(std::uint64_t seed, std::int64_t episode) {
  return derive_seed(seed, kEnvStream, static_cast<std::uint64_t>(episode));
}

// Thrown when a target, feature or weight becomes NaN or infinite. The learner keeps the
// last network that was entirely finite (Learner::mlp()).
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EpisodeRecord {
  int outcome = kOutcomeTruncated;
  double episode_return = 0.0;  // undiscounted sum of rewards
  int steps = 0;                // control steps
};

// Outcome counts and means over a set of episodes (an evaluation, or a round's training
// episodes), accumulated in episode order.
struct EpisodeStats {
  std::int64_t after_episodes = 0;  // training episodes done when measured
  int episodes = 0;
  std::map<int, int> outcomes;  // outcome code -> episodes
  double sum_return = 0.0;
  std::int64_t sum_steps = 0;
  std::int64_t sum_success_steps = 0;

  void add(const EpisodeRecord& r);
  int count(int outcome) const;
  int successes() const { return count(kOutcomeSuccess); }
  double success_rate() const;
  double mean_return() const;
  double mean_steps() const;
  double mean_steps_to_success() const;  // NaN without successes
};

// Calls a policy as policy(view) or, for stochastic policies, policy(view, rng). A policy is
// only ever given the agent's view (E::View), never the episode.
template <class Policy, class View>
int call_policy(Policy& policy, const View& v, Rng& rng) {
  if constexpr (std::is_invocable_r_v<int, Policy&, const View&, Rng&>) {
    return policy(v, rng);
  } else {
    return policy(v);
  }
}

// One episode of `policy` from env.reset(seed), at most max_steps steps. A stochastic policy
// draws from Rng(derive_seed(seed, kExploreStream, 0)).
template <Environment E, class Policy>
EpisodeRecord run_episode(const E& env, Policy& policy, std::uint64_t seed, int max_steps) {
  typename E::Episode s = env.reset(seed);
  Rng rng(derive_seed(seed, kExploreStream, 0));
  const int na = env.num_actions();
  EpisodeRecord rec;
  while (rec.steps < max_steps) {
    const int a = call_policy(policy, env.view(s), rng);
    if (a < 0 || a >= na) {
      throw std::out_of_range(fmt::format("policy chose action {} of {}", a, na));
    }
    const Transition t = env.step(s, a);
    rec.episode_return += t.reward;
    ++rec.steps;
    if (t.terminal) {
      rec.outcome = t.outcome;
      break;
    }
  }
  return rec;
}

// Runs one episode per seed on the pool, one policy object per worker from make_policy(); the
// records in seed order.
template <Environment E, class MakePolicy>
std::vector<EpisodeRecord> play_episodes(const E& env, MakePolicy&& make_policy, std::span<const std::uint64_t> seeds,
                                         int max_steps, ThreadPool& pool) {
  using Policy = std::invoke_result_t<MakePolicy&>;
  std::vector<Policy> policies;
  policies.reserve(static_cast<std::size_t>(pool.size()));
  for (int w = 0; w < pool.size(); ++w) policies.push_back(make_policy());
  std::vector<EpisodeRecord> records(seeds.size());
  pool.parallel_for(static_cast<int>(seeds.size()), [&](int i, int w) {
    const auto k = static_cast<std::size_t>(i);
    records[k] = run_episode(env, policies[static_cast<std::size_t>(w)], seeds[k], max_steps);
  });
  return records;
}

// The same, summarised in seed order (so the result is independent of the thread count).
template <Environment E, class MakePolicy>
EpisodeStats evaluate(const E& env, MakePolicy&& make_policy, std::span<const std::uint64_t> seeds,
                      int max_steps, ThreadPool& pool) {
  EpisodeStats stats;
  for (const auto& r : play_episodes(env, std::forward<MakePolicy>(make_policy), seeds, max_steps, pool)) stats.add(r);
  return stats;
}
template <Environment E, class MakePolicy>
EpisodeStats evaluate(const E& env, MakePolicy&& make_policy, std::span<const std::uint64_t> seeds,
                      int max_steps, int threads = 1) {
  ThreadPool pool(threads);
  return evaluate(env, std::forward<MakePolicy>(make_policy), seeds, max_steps, pool);
}

// What an algorithm's step() gets besides the state.
struct StepContext {
  double gamma = 0.9;
  double epsilon = 0.0;
  Rng* rng = nullptr;  // the episode's exploration generator
};

// The samples of one episode, one row per step, kept until the merge. Buffers keep their
// capacity across episodes. The first non-finite feature or target is remembered (the
// rows are still stored; the learner refuses to merge them).
class SampleSink {
 public:
  void reset(int features, int outputs, bool masked);
  void push(std::span<const double> x, std::span<const double> targets,
            std::span<const double> mask = {});
  void push_value(std::span<const double> x, double target) {
    push(x, std::span<const double>(&target, 1));
  }

  int size() const { return rows_; }
  std::span<const double> input(int i) const { return row(inputs_, features_, i); }
  std::span<const double> target(int i) const { return row(targets_, outputs_, i); }
  std::span<const double> mask(int i) const {
    return masked_ ? row(mask_, outputs_, i) : std::span<const double>();
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  // The rows and the error as a message between ranks, and back (read() replaces the
  // contents; throws std::runtime_error for a message that does not fit).
  void write(ByteWriter& w) const;
  void read(ByteReader& r);

 private:
  static std::span<const double> row(const std::vector<double>& v, int width, int i) {
    return {v.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(width),
            static_cast<std::size_t>(width)};
  }
  int features_ = 0, outputs_ = 0, rows_ = 0;
  bool masked_ = false;
  std::vector<double> inputs_, targets_, mask_;
  std::string error_;
};

struct Progress {
  std::int64_t episodes = 0;                               // training episodes done
  std::int64_t max_episodes = 0;                           // budget
  std::int64_t rounds = 0;                                 // training rounds done
  std::int64_t samples = 0;                                // samples collected since the start
  int replay_size = 0;                                     // samples in the replay window
  double loss = std::numeric_limits<double>::quiet_NaN();  // last epoch of the last round
  double eta = 0.0;                                        // learning rate of the last round
  double epsilon = 0.0;                                    // exploration of the next episode
  EpisodeStats last_round;  // the last round's training episodes (with exploration)
  std::optional<EpisodeStats> last_evaluation;
  double seconds = 0.0;      // wall clock since train() started, s
  double cpu_seconds = 0.0;  // CPU time of the learner's threads since train() started, s
  const Mlp* mlp = nullptr;  // the current network, valid during the callback
};

// Everything of a Learner besides its network and config that decides how training goes on:
// a checkpoint holds it (rl/model_file.hpp), so that a run resumed from it is bit-identical to
// one never interrupted. The generators need no state of their own: every episode's and every
// round's generator is derived from the run seed and the episode or round number.
struct LearnerState {
  std::int64_t episodes = 0;  // training episodes done
  std::int64_t rounds = 0;    // training rounds done (round r shuffles with kTrainStream, r)
  std::int64_t samples = 0;   // samples collected since the start
  double loss = std::numeric_limits<double>::quiet_NaN();  // of the last round
  double eta = 0.0;                                        // of the last round
  ReplayBuffer::Snapshot replay;  // the replay window's rows and ring position
  std::vector<double> velocity;   // back-propagation's momentum velocity, flat parameter order
  EpisodeStats last_round;
  std::optional<EpisodeStats> last_evaluation;
};

// Where a learner's rounds spent their time (wall clock, s) and what they sent between ranks:
// for docs/scaling.md's cost model. Counted since construction, on every rank.
struct RoundCosts {
  std::int64_t rounds = 0;
  double rollout_seconds = 0.0;   // this rank's episodes
  double message_seconds = 0.0;   // gathering samples and broadcasting weights, waits included
  double train_seconds = 0.0;     // merge and back-propagation (rank 0)
  std::uint64_t bytes_gathered = 0;   // samples received (rank 0) or sent (others)
  std::uint64_t bytes_broadcast = 0;  // weights sent (rank 0) or received (others)
};

struct Callbacks {
  std::function<void(const Progress&)> on_round;                       // after every round
  std::function<void(const EpisodeStats&, const Mlp&)> on_evaluation;  // e.g. checkpoint
  std::function<bool()> stop_requested;                                // polled per round
};

struct TrainReport {
  Progress progress;
  bool stopped_early = false;  // stop_requested() said so before the budget was used
};

template <Environment E, class Algorithm>
class Learner {
 public:
  using Episode = typename E::Episode;
  using Worker = typename Algorithm::Worker;

  // `initial` must have env.num_features() inputs and algorithm.num_outputs(env) outputs.
  // start_episode > 0 resumes schedules and seeds after that many episodes (the replay
  // window starts empty).
  Learner(E env, LearnerConfig config, Mlp initial, Algorithm algorithm = Algorithm{},
          std::int64_t start_episode = 0)
      : env_(std::move(env)),
        config_(std::move(config)),
        algo_(std::move(algorithm)),
        mlp_(std::move(initial)),
        backprop_((validate(), mlp_.shape())),
        replay_(config_.replay_window, env_.num_features(), algo_.num_outputs(env_),
                algo_.masked()),
        pool_(config_.threads),
        episodes_(start_episode),
        test_seeds_(test_episode_seeds(config_.test_seed, config_.test_episodes)) {
    backprop_.set_thread_pool(&pool_);
    workers_.reserve(static_cast<std::size_t>(pool_.size()));
    for (int w = 0; w < pool_.size(); ++w) workers_.push_back(algo_.make_worker(env_));
    sinks_.resize(static_cast<std::size_t>(config_.episodes_per_round));
    records_.resize(static_cast<std::size_t>(config_.episodes_per_round));
  }
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Spreads every round's rollouts and every evaluation's episodes over the ranks of
  // `group` (all ranks construct the same learner and call train() together): rank r plays
  // the round's episodes j with j % size == r and sends their samples to rank 0, which
  // merges them in episode order, trains and sends the weights back. Rank 0 alone runs the
  // callbacks and holds the replay window. Results are bit-identical for any number of
  // ranks. nullptr: this process alone.
  void set_group(const Group* group) { group_ = group && group->size() > 1 ? group : nullptr; }
  bool is_root() const { return !group_ || group_->rank() == 0; }

  const E& env() const { return env_; }
  const LearnerConfig& config() const { return config_; }
  const Algorithm& algorithm() const { return algo_; }
  // The current network; after a DivergenceError, the last finite one.
  const Mlp& mlp() const { return mlp_; }
  std::int64_t episodes_done() const { return episodes_; }
  std::int64_t samples_collected() const { return samples_; }
  const ReplayBuffer& replay() const { return replay_; }
  const std::vector<std::uint64_t>& test_seeds() const { return test_seeds_; }
  const std::optional<EpisodeStats>& last_evaluation() const { return last_eval_; }
  const RoundCosts& round_costs() const { return costs_; }

  // For checkpoints: export_state() after a round (or in a callback), import_state() on a
  // learner constructed with the same environment, config and the checkpoint's network.
  // import_state throws std::invalid_argument naming what does not fit.
  LearnerState export_state() const {
    LearnerState s;
    s.episodes = episodes_;
    s.rounds = rounds_;
    s.samples = samples_;
    s.loss = loss_;
    s.eta = eta_;
    s.replay = replay_.snapshot();
    s.velocity = backprop_.velocity();
    s.last_round = round_stats_;
    s.last_evaluation = last_eval_;
    return s;
  }
  void import_state(const LearnerState& s) {
    if (s.episodes < 0 || s.rounds < 0 || s.samples < 0 || s.rounds > s.episodes ||
        s.samples < s.replay.total) {
      throw std::invalid_argument(fmt::format(
          "learner state: {} episodes, {} rounds, {} samples ({} in the replay window) do not "
          "fit together",
          s.episodes, s.rounds, s.samples, s.replay.total));
    }
    if (!s.velocity.empty() && s.velocity.size() != mlp_.num_parameters()) {
      throw std::invalid_argument(fmt::format("learner state: a velocity of {} values for a network of {}",
                                              s.velocity.size(), mlp_.num_parameters()));
    }
    replay_.restore(s.replay);  // checks before it changes anything
    if (!s.velocity.empty()) backprop_.set_velocity(s.velocity);
    episodes_ = s.episodes;
    rounds_ = s.rounds;
    samples_ = s.samples;
    loss_ = s.loss;
    eta_ = s.eta;
    round_stats_ = s.last_round;
    last_eval_ = s.last_evaluation;
  }

  // One round: rollouts, merge, training. Returns false (doing nothing) once the episode
  // budget is used up. Throws DivergenceError on non-finite samples or weights.
  bool run_round() {
    if (failed_) throw std::logic_error("Learner: training already diverged");
    if (episodes_ >= config_.max_episodes) return false;
    const std::int64_t first = episodes_;
    const int n = static_cast<int>(
        std::min<std::int64_t>(config_.episodes_per_round, config_.max_episodes - first));
    ++costs_.rounds;
    if (group_) {
      if (!distributed_rollouts(first, n)) return true;  // not rank 0: the weights came back
      try {
        timed(costs_.train_seconds, [&] { merge_and_train(first, n); });
      } catch (const DivergenceError& e) {
        send_round_result(e.what());
        throw;
      }
      send_round_result({});
      return true;
    }
    timed(costs_.rollout_seconds, [&] {
      pool_.parallel_for(n, [&](int j, int w) {
        const auto k = static_cast<std::size_t>(j);
        rollout(first + j, workers_[static_cast<std::size_t>(w)], sinks_[k], records_[k]);
      });
    });
    timed(costs_.train_seconds, [&] { merge_and_train(first, n); });
    return true;
  }

 private:
  template <class F>
  static void timed(double& total, F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Rank 0 merges the round's samples in episode order and trains.
  void merge_and_train(std::int64_t first, int n) {

    // Merge in episode order; refuse the whole round if any sample is not finite.
    for (int j = 0; j < n; ++j) {
      const SampleSink& sink = sinks_[static_cast<std::size_t>(j)];
      if (!sink.ok()) {
        failed_ = true;
        throw DivergenceError(
            fmt::format("{} diverged: training episode {}: {}; the network of episode {} is kept",
                        Algorithm::kName, first + j, sink.error(), first));
      }
    }
    round_stats_ = EpisodeStats{};
    for (int j = 0; j < n; ++j) {
      const SampleSink& sink = sinks_[static_cast<std::size_t>(j)];
      for (int i = 0; i < sink.size(); ++i)
        replay_.add(sink.input(i), sink.target(i), sink.mask(i));
      samples_ += sink.size();
      round_stats_.add(records_[static_cast<std::size_t>(j)]);
    }
    episodes_ = first + n;
    round_stats_.after_episodes = episodes_;
    ++rounds_;

    if (replay_.size() > 0) {
      backup_ = mlp_;
      eta_ = config_.eta.at(episodes_);
      Rng rng(derive_seed(config_.seed, kTrainStream, static_cast<std::uint64_t>(rounds_)));
      loss_ = backprop_.train(mlp_, replay_.inputs(), replay_.targets(), replay_.mask(),
                              config_.backprop, eta_, rng);
      if (!std::isfinite(loss_) || !mlp_.all_finite()) {
        mlp_ = backup_;
        episodes_ = first;
        failed_ = true;
        throw DivergenceError(fmt::format(
            "{} diverged: training round {} (eta {}) gave {}; the network of episode {} is "
            "kept",
            Algorithm::kName, rounds_, eta_,
            std::isfinite(loss_) ? "non-finite weights" : fmt::format("loss {}", loss_), first));
      }
    }
  }

  // This rank's share of the round's episodes; their samples go to rank 0. Returns true on
  // rank 0 (sinks_ and records_ then hold every episode); elsewhere, after taking the
  // round's outcome from rank 0, false.
  bool distributed_rollouts(std::int64_t first, int n) {
    const int size = group_->size(), rank = group_->rank();
    std::vector<int> mine;
    for (int j = rank; j < n; j += size) mine.push_back(j);
    timed(costs_.rollout_seconds, [&] {
      pool_.parallel_for(static_cast<int>(mine.size()), [&](int i, int w) {
        const auto k = static_cast<std::size_t>(mine[static_cast<std::size_t>(i)]);
        rollout(first + static_cast<std::int64_t>(k), workers_[static_cast<std::size_t>(w)], sinks_[k], records_[k]);
      });
    });
    ByteWriter out;
    if (rank != 0) {
      out.put<std::uint64_t>(mine.size());
      for (const int j : mine) {
        const auto k = static_cast<std::size_t>(j);
        out.put<int>(j);
        sinks_[k].write(out);
        out.put(records_[k]);
      }
    }
    costs_.bytes_gathered += out.bytes().size();
    std::vector<std::vector<std::uint8_t>> all;
    timed(costs_.message_seconds, [&] { all = group_->gather_to_root(std::move(out.bytes())); });
    if (rank != 0) {
      timed(costs_.message_seconds, [&] { receive_round_result(); });
      return false;
    }
    for (const auto& b : all) costs_.bytes_gathered += b.size();
    for (int r = 1; r < size; ++r) {
      ByteReader in(all[static_cast<std::size_t>(r)]);
      const auto count = in.get<std::uint64_t>();
      for (std::uint64_t c = 0; c < count; ++c) {
        const int j = in.get<int>();
        if (j < 0 || j >= n || j % size != r) throw std::runtime_error(fmt::format("rank {} sent episode slot {}", r, j));
        const auto k = static_cast<std::size_t>(j);
        sinks_[k].read(in);
        records_[k] = in.get<EpisodeRecord>();
      }
    }
    return true;
  }

  // Rank 0 to the others after a round: ok (the weights and counters) or the divergence.
  void send_round_result(const std::string& error) {
    ByteWriter w;
    w.put_string(error);
    w.put(episodes_);
    w.put(rounds_);
    w.put(samples_);
    w.put(loss_);
    w.put(eta_);
    w.put_span(std::span<const double>(mlp_.parameters()));
    costs_.bytes_broadcast += w.bytes().size();
    timed(costs_.message_seconds, [&] { group_->broadcast(w.bytes()); });
  }
  void receive_round_result() {
    std::vector<std::uint8_t> bytes;
    group_->broadcast(bytes);
    costs_.bytes_broadcast += bytes.size();
    ByteReader r(bytes);
    const std::string error = r.get_string();
    episodes_ = r.get<std::int64_t>();
    rounds_ = r.get<std::int64_t>();
    samples_ = r.get<std::int64_t>();
    loss_ = r.get<double>();
    eta_ = r.get<double>();
    const std::vector<double> p = r.get_vector<double>();
    if (p.size() != mlp_.num_parameters()) throw std::runtime_error("rank 0 sent a network of another size");
    mlp_.set_parameters(p);
    if (!error.empty()) {
      failed_ = true;
      throw DivergenceError(error);
    }
  }

  // Everything rank 0's learner state holds that the others need to play: the network and
  // the counters (after a resume, say).
  void share_start() {
    ByteWriter w;
    w.put(episodes_);
    w.put(rounds_);
    w.put(samples_);
    w.put_span(std::span<const double>(mlp_.parameters()));
    if (group_->rank() != 0) w.bytes().clear();
    group_->broadcast(w.bytes());
    if (group_->rank() == 0) return;
    ByteReader r(w.bytes());
    episodes_ = r.get<std::int64_t>();
    rounds_ = r.get<std::int64_t>();
    samples_ = r.get<std::int64_t>();
    const std::vector<double> p = r.get_vector<double>();
    if (p.size() != mlp_.num_parameters()) throw std::runtime_error("rank 0 sent a network of another size");
    mlp_.set_parameters(p);
  }

  // Rank 0's decision, on every rank.
  bool agree(bool rank0_says) const {
    ByteWriter w;
    w.put<std::uint8_t>(rank0_says ? 1 : 0);
    group_->broadcast(w.bytes());
    return ByteReader(w.bytes()).get<std::uint8_t>() != 0;
  }

 public:

  // Greedy evaluation (epsilon 0) on the test episodes with the current network.
  // With a group, every rank plays the test episodes i with i % size == rank; rank 0 gets
  // the statistics of all of them (in seed order), the others an empty count.
  EpisodeStats evaluate() {
    EpisodeStats s;
    if (!group_) {
      s = rl::evaluate(
          env_, [&] { return algo_.make_greedy_policy(env_, mlp_, config_.gamma); }, test_seeds_,
          config_.max_steps_per_episode, pool_);
    } else {
      const std::vector<std::uint64_t> mine = my_share(*group_, std::span<const std::uint64_t>(test_seeds_));
      const auto greedy = [&] { return algo_.make_greedy_policy(env_, mlp_, config_.gamma); };
      std::vector<EpisodeRecord> own = play_episodes(env_, greedy, mine, config_.max_steps_per_episode, pool_);
      for (const EpisodeRecord& r : gather_dealt(*group_, std::move(own), test_seeds_.size())) s.add(r);
    }
    s.after_episodes = episodes_;
    last_eval_ = s;
    return s;
  }

  // Rounds until the budget is used up or callbacks.stop_requested() returns true; evaluates
  // every eval_every_episodes and at the end (if test_episodes > 0).
  TrainReport train(const Callbacks& callbacks = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = cpu_seconds();
    TrainReport report;
    const auto seconds = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    const bool evaluating = config_.test_episodes > 0;
    if (group_) share_start();
    while (true) {
      bool stop = is_root() && callbacks.stop_requested && callbacks.stop_requested();
      if (group_) stop = agree(stop);  // every rank stops after the same round
      if (stop) {
        report.stopped_early = episodes_ < config_.max_episodes;
        break;
      }
      const std::int64_t before = episodes_;
      if (!run_round()) break;
      const std::int64_t every = config_.eval_every_episodes;
      if (evaluating && every > 0 && episodes_ / every > before / every) {
        evaluate();
        if (is_root() && callbacks.on_evaluation) callbacks.on_evaluation(*last_eval_, mlp_);
      }
      if (is_root() && callbacks.on_round) callbacks.on_round(progress(seconds(), cpu_seconds() - cpu0));
    }
    // A stopped run evaluates nothing more: it resumes later on the uninterrupted schedule.
    if (evaluating && !report.stopped_early &&
        (!last_eval_ || last_eval_->after_episodes != episodes_)) {
      evaluate();
      if (is_root() && callbacks.on_evaluation) callbacks.on_evaluation(*last_eval_, mlp_);
    }
    report.progress = progress(seconds(), cpu_seconds() - cpu0);
    return report;
  }

  // CPU time of the calling thread and of the learner's pool, s (train() reports the part
  // spent in it).
  double cpu_seconds() const { return thread_cpu_seconds() + pool_.worker_cpu_seconds(); }

  Progress progress(double seconds = 0.0, double cpu_seconds = 0.0) const {
    Progress p;
    p.episodes = episodes_;
    p.max_episodes = config_.max_episodes;
    p.rounds = rounds_;
    p.samples = samples_;
    p.replay_size = replay_.size();
    p.loss = loss_;
    p.eta = eta_;
    p.epsilon = config_.epsilon.at(episodes_);
    p.last_round = round_stats_;
    p.last_evaluation = last_eval_;
    p.seconds = seconds;
    p.cpu_seconds = cpu_seconds;
    p.mlp = &mlp_;
    return p;
  }

 private:
  int validate() const {
    config_.validate();
    mlp_.shape().validate();
    if (mlp_.num_layers() == 0) throw std::invalid_argument("Learner: empty network");
    if (env_.num_actions() < 1) throw std::invalid_argument("Learner: environment has no actions");
    if (mlp_.num_inputs() != env_.num_features() || mlp_.num_outputs() != algo_.num_outputs(env_)) {
      throw std::invalid_argument(fmt::format(
          "{}: network {} does not fit the environment ({} features, {} outputs needed)",
          Algorithm::kName, mlp_.shape().describe(), env_.num_features(), algo_.num_outputs(env_)));
    }
    return 0;
  }

  void rollout(std::int64_t episode, Worker& worker, SampleSink& sink, EpisodeRecord& rec) const {
    sink.reset(env_.num_features(), algo_.num_outputs(env_), algo_.masked());
    const auto index = static_cast<std::uint64_t>(episode);
    Rng rng(derive_seed(config_.seed, kExploreStream, index));
    Episode s = env_.reset(training_episode_seed(config_.seed, episode));
    const StepContext ctx{config_.gamma, config_.epsilon.at(episode), &rng};
    algo_.begin_episode(worker);
    rec = EpisodeRecord{};
    while (rec.steps < config_.max_steps_per_episode) {
      const Transition t = algo_.step(env_, mlp_, worker, s, ctx, sink);
      rec.episode_return += t.reward;
      ++rec.steps;
      if (t.terminal) {
        rec.outcome = t.outcome;
        break;
      }
    }
  }

  E env_;
  LearnerConfig config_;
  Algorithm algo_;
  Mlp mlp_;
  Backprop backprop_;
  ReplayBuffer replay_;
  ThreadPool pool_;
  std::vector<Worker> workers_;
  std::vector<SampleSink> sinks_;       // one per episode slot of a round
  std::vector<EpisodeRecord> records_;  // idem
  std::int64_t episodes_ = 0;
  std::int64_t rounds_ = 0;
  std::int64_t samples_ = 0;
  double loss_ = std::numeric_limits<double>::quiet_NaN();
  double eta_ = 0.0;
  EpisodeStats round_stats_;
  std::optional<EpisodeStats> last_eval_;
  std::vector<std::uint64_t> test_seeds_;
  Mlp backup_;
  bool failed_ = false;
  const Group* group_ = nullptr;
  RoundCosts costs_;
};

}  // namespace sslrl::rl
