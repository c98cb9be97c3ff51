#include "rl/learner.hpp"

#include <nlohmann/json.hpp>

#include <type_traits>

namespace sslrl::rl {

double EpsilonSchedule::at(std::int64_t episode) const {
  if (!(decay_episodes > 0.0)) return end;
  const double f = std::min(1.0, static_cast<double>(episode) / decay_episodes);
  return start + (end - start) * f;
}

namespace {

void require(bool ok, std::string_view field, const std::string& value, std::string_view range) {
  if (!ok) {
    throw std::invalid_argument(
        fmt::format("learner config: {} = {}: must be {}", field, value, range));
  }
}

}  // namespace

void LearnerConfig::validate() const {
  require(gamma >= 0.0 && gamma <= 1.0, "gamma", fmt::format("{}", gamma), "in [0, 1]");
  for (const auto& [name, v] : {std::pair<std::string_view, double>{"epsilon.start", epsilon.start},
                                {"epsilon.end", epsilon.end}}) {
    require(v >= 0.0 && v <= 1.0, name, fmt::format("{}", v), "in [0, 1]");
  }
  require(std::isfinite(epsilon.decay_episodes), "epsilon.decay_episodes",
          fmt::format("{}", epsilon.decay_episodes), "finite (<= 0: constant epsilon.end)");
  require(eta.eta0 > 0.0 && std::isfinite(eta.eta0), "eta.eta0", fmt::format("{}", eta.eta0),
          "> 0 and finite");
  require(std::isfinite(eta.tau), "eta.tau", fmt::format("{}", eta.tau),
          "finite (<= 0: constant eta)");
  backprop.validate();
  require(episodes_per_round >= 1, "episodes_per_round", fmt::format("{}", episodes_per_round),
          ">= 1");
  require(replay_window >= 1, "replay_window", fmt::format("{}", replay_window), ">= 1");
  require(max_episodes >= 0, "max_episodes", fmt::format("{}", max_episodes), ">= 0");
  require(max_steps_per_episode >= 1, "max_steps_per_episode",
          fmt::format("{}", max_steps_per_episode), ">= 1");
  require(threads >= 0 && threads <= 1024, "threads", fmt::format("{}", threads),
          "in [0, 1024] (0 = all cores)");
  require(test_episodes >= 0, "test_episodes", fmt::format("{}", test_episodes), ">= 0");
  require(eval_every_episodes >= 0, "eval_every_episodes", fmt::format("{}", eval_every_episodes),
          ">= 0 (0 = only at the end)");
}

void to_json(nlohmann::json& j, const LearnerConfig& c) {
  j = nlohmann::json{
      {"gamma", c.gamma},
      {"epsilon",
       {{"start", c.epsilon.start},
        {"end", c.epsilon.end},
        {"decay_episodes", c.epsilon.decay_episodes}}},
      {"eta", {{"eta0", c.eta.eta0}, {"tau", c.eta.tau}}},
      {"backprop",
       {{"mode", c.backprop.mode == BackpropMode::kBatch ? "batch" : "sequential"},
        {"minibatch", c.backprop.minibatch},
        {"epochs", c.backprop.epochs},
        {"momentum", c.backprop.momentum},
        {"shuffle", c.backprop.shuffle},
        {"precision", to_string(c.backprop.precision)}}},
      {"episodes_per_round", c.episodes_per_round},
      {"replay_window", c.replay_window},
      {"max_episodes", c.max_episodes},
      {"max_steps_per_episode", c.max_steps_per_episode},
      {"threads", c.threads},
      {"seed", c.seed},
      {"test_seed", c.test_seed},
      {"test_episodes", c.test_episodes},
      {"eval_every_episodes", c.eval_every_episodes},
  };
}

namespace {

// Reads j[key] into v if present, refusing a value of another JSON type or outside T's range
// (nlohmann's get<int>() of 1e300 would be undefined behaviour); validate() checks the
// ranges of the fields.
template <class T>
void read(const nlohmann::json& j, const char* key, T& v) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  const auto bad = [&](std::string_view what) {
    std::string text = it->dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    throw std::invalid_argument(fmt::format("learner config: {} = {}: must be {}", key, text, what));
  };
  if constexpr (std::is_same_v<T, bool>) {
    if (!it->is_boolean()) bad("true or false");
    v = it->template get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    const std::string range = fmt::format("an integer in [{}, {}]", std::numeric_limits<T>::min(),
                                          std::numeric_limits<T>::max());
    if (!it->is_number_integer()) bad(range);
    if (it->is_number_unsigned()) {
      const auto u = it->template get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) bad(range);
      v = static_cast<T>(u);
    } else {
      const auto i = it->template get<std::int64_t>();
      if constexpr (std::is_unsigned_v<T>) {
        if (i < 0) bad(range);
      } else {
        if (i < std::numeric_limits<T>::min() || i > std::numeric_limits<T>::max()) bad(range);
      }
      v = static_cast<T>(i);
    }
  } else {
    if (!it->is_number()) bad("a number");
    v = it->template get<T>();
  }
}

void reject_unknown(const nlohmann::json& j, std::string_view where,
                    std::initializer_list<std::string_view> known) {
  if (!j.is_object()) {
    throw std::invalid_argument(fmt::format("learner config{}: expected an object", where));
  }
  for (const auto& [key, value] : j.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw std::invalid_argument(fmt::format("learner config{}: unknown key '{}'", where, key));
    }
  }
}

}  // namespace

void from_json(const nlohmann::json& j, LearnerConfig& c) {
  c = LearnerConfig{};
  reject_unknown(j, "",
                 {"gamma", "epsilon", "eta", "backprop", "episodes_per_round", "replay_window",
                  "max_episodes", "max_steps_per_episode", "threads", "seed", "test_seed",
                  "test_episodes", "eval_every_episodes"});
  read(j, "gamma", c.gamma);
  if (auto it = j.find("epsilon"); it != j.end()) {
    reject_unknown(*it, ".epsilon", {"start", "end", "decay_episodes"});
    read(*it, "start", c.epsilon.start);
    read(*it, "end", c.epsilon.end);
    read(*it, "decay_episodes", c.epsilon.decay_episodes);
  }
  if (auto it = j.find("eta"); it != j.end()) {
    reject_unknown(*it, ".eta", {"eta0", "tau"});
    read(*it, "eta0", c.eta.eta0);
    read(*it, "tau", c.eta.tau);
  }
  if (auto it = j.find("backprop"); it != j.end()) {
    reject_unknown(*it, ".backprop", {"mode", "minibatch", "epochs", "momentum", "shuffle", "precision"});
    if (auto m = it->find("mode"); m != it->end()) {
      if (!m->is_string()) throw std::invalid_argument("learner config.backprop: mode must be a string");
      const auto mode = m->get<std::string>();
      if (mode == "batch") {
        c.backprop.mode = BackpropMode::kBatch;
      } else if (mode == "sequential") {
        c.backprop.mode = BackpropMode::kSequential;
      } else {
        throw std::invalid_argument(
            fmt::format("learner config.backprop: mode '{}' (allowed: batch, sequential)", mode));
      }
    }
    read(*it, "minibatch", c.backprop.minibatch);
    read(*it, "epochs", c.backprop.epochs);
    read(*it, "momentum", c.backprop.momentum);
    read(*it, "shuffle", c.backprop.shuffle);
    // Absent in checkpoints written before float32 existed: they trained in float64.
    if (auto p = it->find("precision"); p != it->end()) {
      if (!p->is_string()) throw std::invalid_argument("learner config.backprop: precision must be a string");
      try {
        c.backprop.precision = parse_precision(p->get<std::string>());
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("learner config.backprop: {}", e.what()));
      }
    }
  }
  read(j, "episodes_per_round", c.episodes_per_round);
  read(j, "replay_window", c.replay_window);
  read(j, "max_episodes", c.max_episodes);
  read(j, "max_steps_per_episode", c.max_steps_per_episode);
  read(j, "threads", c.threads);
  read(j, "seed", c.seed);
  read(j, "test_seed", c.test_seed);
  read(j, "test_episodes", c.test_episodes);
  read(j, "eval_every_episodes", c.eval_every_episodes);
}

std::vector<std::uint64_t> test_episode_seeds(std::uint64_t test_seed, int count) {
  std::vector<std::uint64_t> seeds;
  seeds.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    seeds.push_back(derive_seed(test_seed, kTestStream, static_cast<std::uint64_t>(i)));
  }
  return seeds;
}

void EpisodeStats::add(const EpisodeRecord& r) {
  ++episodes;
  ++outcomes[r.outcome];
  sum_return += r.episode_return;
  sum_steps += r.steps;
  if (r.outcome == kOutcomeSuccess) sum_success_steps += r.steps;
}

int EpisodeStats::count(int outcome) const {
  const auto it = outcomes.find(outcome);
  return it == outcomes.end() ? 0 : it->second;
}

double EpisodeStats::success_rate() const {
  return episodes > 0 ? static_cast<double>(successes()) / episodes : 0.0;
}

double EpisodeStats::mean_return() const {
  return episodes > 0 ? sum_return / episodes : 0.0;
}

double EpisodeStats::mean_steps() const {
  return episodes > 0 ? static_cast<double>(sum_steps) / episodes : 0.0;
}

double EpisodeStats::mean_steps_to_success() const {
  const int s = successes();
  return s > 0 ? static_cast<double>(sum_success_steps) / s
               : std::numeric_limits<double>::quiet_NaN();
}

void SampleSink::write(ByteWriter& w) const {
  w.put(features_);
  w.put(outputs_);
  w.put(masked_);
  w.put(rows_);
  w.put_span(std::span<const double>(inputs_));
  w.put_span(std::span<const double>(targets_));
  w.put_span(std::span<const double>(mask_));
  w.put_string(error_);
}

void SampleSink::read(ByteReader& r) {
  const int features = r.get<int>(), outputs = r.get<int>();
  const bool masked = r.get<bool>();
  const int rows = r.get<int>();
  std::vector<double> inputs = r.get_vector<double>(), targets = r.get_vector<double>(), mask = r.get_vector<double>();
  std::string error = r.get_string();
  const auto n = static_cast<std::size_t>(rows);
  if (features < 0 || outputs < 0 || rows < 0 ||
      inputs.size() != n * static_cast<std::size_t>(features) || targets.size() != n * static_cast<std::size_t>(outputs) ||
      mask.size() != (masked ? n * static_cast<std::size_t>(outputs) : 0)) {
    throw std::runtime_error(fmt::format("samples from another rank do not fit: {} rows of {} features, {} outputs",
                                         rows, features, outputs));
  }
  features_ = features;
  outputs_ = outputs;
  masked_ = masked;
  rows_ = rows;
  inputs_ = std::move(inputs);
  targets_ = std::move(targets);
  mask_ = std::move(mask);
  error_ = std::move(error);
}

void SampleSink::reset(int features, int outputs, bool masked) {
  features_ = features;
  outputs_ = outputs;
  masked_ = masked;
  rows_ = 0;
  inputs_.clear();
  targets_.clear();
  mask_.clear();
  error_.clear();
}

void SampleSink::push(std::span<const double> x, std::span<const double> targets,
                      std::span<const double> mask) {
  if (static_cast<int>(x.size()) != features_ || static_cast<int>(targets.size()) != outputs_ ||
      (masked_ && static_cast<int>(mask.size()) != outputs_)) {
    throw std::invalid_argument(fmt::format(
        "sample of {} features, {} targets, {} mask values for a sink of {}, {}{}", x.size(),
        targets.size(), mask.size(), features_, outputs_, masked_ ? " (masked)" : ""));
  }
  if (error_.empty()) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!std::isfinite(x[k])) {
        error_ = fmt::format("step {}: feature {} is {}", rows_, k, x[k]);
        break;
      }
    }
  }
  if (error_.empty()) {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      if (!std::isfinite(targets[k])) {
        error_ = fmt::format("step {}: TD target {} is {}", rows_, k, targets[k]);
        break;
      }
    }
  }
  inputs_.insert(inputs_.end(), x.begin(), x.end());
  targets_.insert(targets_.end(), targets.begin(), targets.end());
  if (masked_) mask_.insert(mask_.end(), mask.begin(), mask.end());
  ++rows_;
}

}  // namespace sslrl::rl
