#include "app/experiment.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <fstream>
#include <sstream>

#include <fmt/ranges.h>

#include "app/toml_reader.hpp"
#include "common/bounded_read.hpp"

namespace sslrl::app {
namespace {

// experiments/exp1_stationary_ball.toml as a string literal, generated at configure time so
// the embedded default and the shipped file can never differ.
constexpr std::string_view kDefaultExperiment =
#include "app/default_experiment.inc"
    ;

constexpr ShippedExperiment kShipped[] = {
#include "app/shipped_experiments.inc"
};

using Keys = std::span<const std::string_view>;

constexpr std::array<std::string_view, 19> kTop = {
    "name",   "title",     "task",      "world", "decision", "actions",   "start",
    "target", "keeper",    "receiver",  "agent", "randomize", "handcoded", "aim",
    "reward", "mlp",       "learning",  "evaluation", "variants"};
constexpr std::array<std::string_view, 4> kTarget = {"mode", "y", "corner_margin", "lead"};
constexpr std::array<std::string_view, 6> kKeeper = {"kind", "delay_ms", "line_offset",
                                                     "react_speed", "max_speed", "spot_y"};
constexpr std::array<std::string_view, 5> kReceiver = {"distance", "bearing_deg", "radius",
                                                       "max_speed", "arrival_speed"};
constexpr std::array<std::string_view, 11> kAgent = {"model", "tracker", "free_motion", "opponent", "opponent_reaction",
                                                     "shot_angle_sigma", "shot_timing_sigma", "shot_velocity_sigma",
                                                     "shot_keeper_sigma", "shot_contact_sigma", "still_ball_speed"};
constexpr std::array<std::string_view, 9> kTracker = {
    "position_noise", "angle_noise", "ball_acceleration", "maneuver_gate", "robot_acceleration",
    "robot_angular_acceleration", "lost_after", "ball_gate", "camera_hold"};
constexpr std::array<std::string_view, 9> kHandcoded = {
    "kick_speed", "hysteresis", "lateral_tolerance", "heading_tolerance", "lateral_exit",
    "heading_exit", "behind_margin", "strike_speed", "staging_distance"};
constexpr std::array<std::string_view, 5> kAim = {"post_margin", "reaction_time", "enough_margin", "candidates",
                                                  "switch_margin"};
constexpr std::array<std::string_view, 4> kRandomSections = {"ball", "robot", "kicker", "vision"};
constexpr std::array<std::string_view, 2> kWorld = {"field", "model"};
constexpr std::array<std::string_view, 7> kDecision = {"steps", "replan_steps", "train_replan_steps", "max_decisions", "d_max",
                                                       "shot_timeout", "time_input"};
constexpr std::array<std::string_view, 6> kActions = {"directions_deg", "speeds", "omegas",
                                                      "turn_in_place", "kick_speed",
                                                      "plate_touch_fails"};
constexpr std::array<std::string_view, 9> kStart = {"ball_x", "ball_y", "agent_distance",
                                                    "agent_bearing_deg", "agent_heading_deg",
                                                    "target_y", "ball_speed", "rho",
                                                    "ball_direction_deg"};
constexpr std::array<std::string_view, 5> kReward = {"goal", "failure", "step", "shaping_weight",
                                                     "staging_distance"};
constexpr std::array<std::string_view, 4> kMlp = {"hidden", "c", "output", "seed"};
constexpr std::array<std::string_view, 16> kLearning = {
    "algorithm", "gamma", "epsilon_start", "epsilon_end", "epsilon_decay_episodes", "eta0",
    "eta_tau", "backprop", "minibatch", "epochs", "momentum", "precision", "episodes_per_round",
    "replay_window", "episodes", "seed"};
constexpr std::array<std::string_view, 4> kEvaluation = {"test_seed", "test_episodes",
                                                         "during_training", "every"};

class Doc {
 public:
  Doc(const TomlReader& r, const toml::table& t, std::string path)
      : r_(r), t_(t), path_(std::move(path)) {}

  const toml::node* get(std::string_view key) const { return t_.get(key); }
  std::string at(std::string_view key) const { return TomlReader::child(path_, key); }

  void number(std::string_view key, double& out, double lo, double hi, std::string_view unit) const {
    if (auto n = get(key)) out = r_.number_in(*n, at(key), lo, hi, unit);
  }
  template <class Int>
  void integer(std::string_view key, Int& out, std::int64_t lo, std::int64_t hi) const {
    if (auto n = get(key)) out = static_cast<Int>(r_.integer_in(*n, at(key), lo, hi));
  }
  void boolean(std::string_view key, bool& out) const {
    if (auto n = get(key)) out = r_.boolean(*n, at(key));
  }
  void range(std::string_view key, tasks::Range& out, double lo, double hi, std::string_view unit) const {
    if (auto n = get(key)) {
      const sim::Vec2 v = r_.vec2(*n, at(key), unit);
      if (v.x > v.y || v.x < lo || v.y > hi) {
        r_.fail(*n, at(key), fmt::format("[{}, {}] must be an interval [lo, hi] inside [{}, {}] {}",
                                         num(v.x), num(v.y), num(lo), num(hi), unit));
      }
      out = {v.x, v.y};
    }
  }
  void list(std::string_view key, std::vector<double>& out, double lo, double hi,
            std::string_view unit, std::size_t max_size = 64) const {
    auto n = get(key);
    if (!n) return;
    auto a = n->as_array();
    if (!a || a->empty() || a->size() > max_size) {
      r_.fail(*n, at(key), fmt::format("expected an array of 1 to {} numbers{}", max_size,
                                       unit.empty() ? "" : fmt::format(" ({})", unit)));
    }
    out.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      out.push_back(r_.number_in((*a)[i], fmt::format("{}[{}]", at(key), i), lo, hi, unit));
    }
  }
  std::string_view string(std::string_view key) const {
    auto n = get(key);
    return n ? r_.string(*n, at(key)) : std::string_view{};
  }
  const toml::node* node(std::string_view key) const { return get(key); }

 private:
  const TomlReader& r_;
  const toml::table& t_;
  std::string path_;
};

Doc section(const TomlReader& r, const toml::table& doc, std::string_view key, Keys allowed,
            const toml::table& empty) {
  const toml::node* n = doc.get(key);
  const toml::table& t = n ? r.table(*n, std::string(key)) : empty;
  r.check_keys(t, std::string(key), allowed);
  return Doc(r, t, std::string(key));
}

// Overlays `over` on `base`: tables merge key by key, anything else replaces.
void merge_into(toml::table& base, const toml::table& over) {
  for (const auto& [key, value] : over) {
    toml::node* existing = base.get(key.str());
    if (existing && existing->is_table() && value.is_table()) {
      merge_into(*existing->as_table(), *value.as_table());
    } else {
      base.insert_or_assign(key.str(), value);
    }
  }
}

}  // namespace

std::vector<std::string> experiment_variants(std::string_view text, std::string_view source) {
  const toml::table doc = parse_toml(text, source);
  const TomlReader r{std::string(source)};
  std::vector<std::string> names;
  if (auto n = doc.get("variants")) {
    for (const auto& [key, value] : r.table(*n, "variants")) {
      r.table(value, fmt::format("variants.{}", key.str()));
      names.emplace_back(key.str());
    }
  }
  // In the order the file lists them (a TOML table has no order of its own): by where each
  // "[variants.NAME]" header first appears; names defined otherwise keep their sorted place last.
  auto position = [&](const std::string& name) {
    const std::size_t p = text.find("[variants." + name + "]");
    return p == std::string_view::npos ? text.size() : p;
  };
  std::stable_sort(names.begin(), names.end(),
                   [&](const std::string& a, const std::string& b) { return position(a) < position(b); });
  return names;
}

ExperimentConfig parse_experiment(std::string_view text, std::string_view source,
                                  std::string_view variant, const WorldPreset* world_preset) {
  const WorldPreset fallback = world_preset ? WorldPreset{} : load_world(std::string(kDefaultWorld));
  const WorldPreset& world = world_preset ? *world_preset : fallback;
  toml::table doc = parse_toml(text, source);
  const TomlReader r{std::string(source)};
  r.check_keys(doc, "", kTop);
  std::string variant_title;
  if (!variant.empty()) {
    const std::vector<std::string> names = experiment_variants(text, source);
    if (std::find(names.begin(), names.end(), variant) == names.end()) {
      throw InputError(fmt::format("{}: no variant '{}'; it has: {}", source, variant,
                                   names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
    }
    const toml::table over = *doc["variants"][variant].as_table();
    toml::table changes = over;
    if (auto t = changes.get("title")) {
      variant_title = std::string(r.string(*t, fmt::format("variants.{}.title", variant)));
      changes.erase("title");
    }
    for (const auto& [key, value] : changes) {
      if (key.str() == "name" || key.str() == "variants" ||
          std::find(kTop.begin(), kTop.end(), key.str()) == kTop.end()) {
        r.fail(value, fmt::format("variants.{}.{}", variant, key.str()),
               "a variant may set title and the sections world, decision, actions, start, target, "
               "keeper, receiver, agent, randomize, handcoded, aim, reward, mlp, learning, evaluation");
      }
    }
    merge_into(doc, changes);
  }
  doc.erase("variants");
  const toml::table empty;
  ExperimentConfig x;
  x.source = std::string(source);
  x.text = std::string(text);
  x.variant = std::string(variant);
  if (auto n = doc.get("name")) x.name = std::string(r.string(*n, "name"));
  if (auto n = doc.get("title")) x.title = std::string(r.string(*n, "title"));
  if (x.name.empty()) x.name = "experiment";
  if (!variant.empty()) {
    x.name += "-" + std::string(variant);
    x.title = variant_title.empty() ? fmt::format("{} ({})", x.title, variant) : variant_title;
  }
  bool pass = false;
  if (auto n = doc.get("task")) {
    const std::string_view task = r.string(*n, "task");
    if (task == "pass") {
      pass = true;
    } else if (task != "shoot") {
      r.fail(*n, "task", "unknown task; allowed: shoot, pass");
    }
  }

  tasks::ShootTaskConfig& t = x.task;
  {
    const Doc w = section(r, doc, "world", kWorld, empty);
    x.field = sim::FieldPreset::thesis;
    if (auto n = w.node("field")) {
      const auto p = sim::parse_field_preset(r.string(*n, w.at("field")));
      if (!p) r.fail(*n, w.at("field"), fmt::format("not a field preset; allowed: {}", sim::kFieldPresetNames));
      x.field = *p;
    }
    if (auto n = w.node("model")) {
      x.world_overrides = read_model_overrides(r, r.table(*n, "world.model"), "world.model");
    }
    x.world = world.name;
    t.model = world_model(x, world);
  }
  {
    const Doc d = section(r, doc, "decision", kDecision, empty);
    d.integer("steps", t.decision_steps, 1, 600);
    d.integer("replan_steps", t.replan_steps, 0, t.decision_steps);
    d.integer("train_replan_steps", t.train_replan_steps, 0, t.decision_steps);
    d.integer("max_decisions", t.max_decisions, 1, 100000);
    d.number("d_max", t.d_max, 0.1, 20.0, "m");
    d.number("shot_timeout", t.shot_timeout, 0.1, 60.0, "s");
    d.boolean("time_input", t.time_input);
  }
  {
    const Doc a = section(r, doc, "actions", kActions, empty);
    a.list("directions_deg", t.directions_deg, -360.0, 360.0, "deg");
    a.list("speeds", t.speeds, 0.0, t.model.robot.max_speed, "m/s");
    a.list("omegas", t.omegas, -t.model.robot.max_angular_speed, t.model.robot.max_angular_speed, "rad/s");
    a.boolean("turn_in_place", t.include_turn_in_place);
    a.number("kick_speed", t.kick_speed, 0.1, t.model.kicker.max_kick_speed, "m/s");
    a.boolean("plate_touch_fails", t.plate_touch_fails);
  }
  {
    const Doc s = section(r, doc, "start", kStart, empty);
    const double hl = 0.5 * t.model.field.length, hw = 0.5 * t.model.field.width;
    s.range("ball_x", t.ball_x, -hl, hl, "m");
    s.range("ball_y", t.ball_y, -hw, hw, "m");
    s.range("agent_distance", t.agent_distance, t.model.robot.radius + t.model.ball.radius + 0.01, t.d_max, "m");
    s.range("agent_bearing_deg", t.agent_bearing_deg, -180.0, 180.0, "deg");
    s.range("agent_heading_deg", t.agent_heading_deg, -180.0, 180.0, "deg");
    const double g = 0.5 * t.model.field.goal_width;
    s.number("target_y", t.target_y, -g, g, "m");
    s.range("ball_speed", t.ball_speed, 0.0, t.model.kicker.max_kick_speed, "m/s");
    s.number("rho", t.rho, 0.0, 2.0, "");
    s.range("ball_direction_deg", t.ball_direction_deg, -180.0, 180.0, "deg");
  }
  {
    const Doc k = section(r, doc, "keeper", kKeeper, empty);
    if (auto n = k.node("kind")) {
      const auto kind = skills::parse_keeper_kind(r.string(*n, k.at("kind")));
      if (!kind) r.fail(*n, k.at("kind"), fmt::format("not a goalkeeper; allowed: {}", skills::kKeeperKindNames));
      t.keeper.kind = *kind;
    }
    k.integer("delay_ms", t.keeper_delay_ms, 0, 200);
    k.number("line_offset", t.keeper.line_offset, 0.0, 1.0, "m");
    k.number("react_speed", t.keeper.react_speed, 0.0, 6.5, "m/s");
    k.number("max_speed", t.keeper.motion.max_speed, 0.01, t.model.robot.max_speed, "m/s");
    const double g = 0.5 * t.model.field.goal_width;
    k.range("spot_y", t.keeper_spot_y, -g, g, "m");
  }
  {
    const Doc v = section(r, doc, "receiver", kReceiver, empty);
    v.range("distance", t.receiver_distance, 0.3, t.model.field.length, "m");
    v.range("bearing_deg", t.receiver_bearing_deg, -180.0, 180.0, "deg");
    v.number("radius", t.receive_radius, 0.0, 1.0, "m");
    v.number("max_speed", t.receive_max_speed, 0.01, 6.5, "m/s");
    v.number("arrival_speed", t.pass_arrival_speed, 0.0, t.receive_max_speed, "m/s");
  }
  {
    // The agent's software: the model it plans with, its tracker, its opponent assumption.
    const Doc a = section(r, doc, "agent", kAgent, empty);
    t.agent_model = sim::ModelParams{};
    t.agent_model.field = t.model.field;
    if (auto n = a.node("model")) {
      // The agent's model of the ball, its robot and its kicker; the field, the clock and the
      // vision are the world's.
      static constexpr std::array<std::string_view, 3> kAgentSections = {"ball", "robot", "kicker"};
      r.check_keys(r.table(*n, "agent.model"), "agent.model", kAgentSections);
      for (const ModelOverride& o : read_model_overrides(r, r.table(*n, "agent.model"), "agent.model")) {
        set_param(t.agent_model, *o.param, o.value);
      }
    }
    if (auto n = a.node("tracker")) {
      const toml::table& tt = r.table(*n, "agent.tracker");
      r.check_keys(tt, "agent.tracker", kTracker);
      const Doc tr(r, tt, "agent.tracker");
      perception::TrackerParams& p = t.tracker;
      tr.number("position_noise", p.position_noise, 1e-6, 1.0, "m");
      tr.number("angle_noise", p.angle_noise, 1e-6, 1.0, "rad");
      tr.number("ball_acceleration", p.ball_acceleration, 1e-6, 1000.0, "m/s^2");
      tr.number("maneuver_gate", p.maneuver_gate, 1e-3, 1000.0, "");
      tr.number("robot_acceleration", p.robot_acceleration, 1e-6, 1000.0, "m/s^2");
      tr.number("robot_angular_acceleration", p.robot_angular_acceleration, 1e-6, 10000.0, "rad/s^2");
      tr.number("lost_after", p.lost_after, 1e-3, 60.0, "s");
      tr.number("ball_gate", p.ball_gate, 1e-3, 100.0, "m");
      tr.number("camera_hold", p.camera_hold, 0.0, 10.0, "s");
    }
    if (auto n = a.node("free_motion")) {
      const auto m = sim::parse_free_motion(r.string(*n, a.at("free_motion")));
      if (!m) r.fail(*n, a.at("free_motion"), fmt::format("not a free motion; allowed: {}", sim::kFreeMotionNames));
      t.free_motion = *m;
    }
    if (auto n = a.node("opponent")) {
      const auto m = tasks::parse_opponent_model(r.string(*n, a.at("opponent")));
      if (!m) r.fail(*n, a.at("opponent"), fmt::format("not an opponent model; allowed: {}", tasks::kOpponentModelNames));
      t.opponent_model = *m;
    }
    a.number("opponent_reaction", t.opponent_reaction, 0.0, 1.0, "s");
    a.number("shot_angle_sigma", t.shot_angle_sigma, 0.0, 0.5, "rad");
    a.number("shot_timing_sigma", t.shot_timing_sigma, 0.0, 0.5, "s");
    a.number("shot_velocity_sigma", t.shot_velocity_sigma, 0.0, 2.0, "m/s");
    a.number("shot_keeper_sigma", t.shot_keeper_sigma, 0.0, 1.0, "m");
    a.number("shot_contact_sigma", t.shot_contact_sigma, 0.0, 0.1, "m");
    a.number("still_ball_speed", t.still_ball_speed, 0.0, 1.0, "m/s");
  }
  {
    // Worlds drawn per training episode: [randomize.<section>] key = [lo, hi].
    const toml::node* n = doc.get("randomize");
    const toml::table& rt = n ? r.table(*n, "randomize") : empty;
    r.check_keys(rt, "randomize", kRandomSections);
    t.randomize.entries.clear();
    for (auto&& [section_key, section_node] : rt) {
      const std::string spath = TomlReader::child("randomize", section_key.str());
      const toml::table& st = r.table(section_node, spath);
      std::vector<std::string_view> keys;
      for (const auto& p : model_params()) {
        if (p.section == section_key.str()) keys.push_back(p.key);
      }
      r.check_keys(st, spath, keys);
      const Doc sd(r, st, spath);
      for (auto&& [key, node] : st) {
        const ModelParam* p = find_model_param(section_key.str(), key.str());
        tasks::Range range;
        sd.range(key.str(), range, p->min, p->max, p->unit);
        t.randomize.entries.push_back({p, range});
      }
    }
  }
  {
    const Doc h = section(r, doc, "handcoded", kHandcoded, empty);
    skills::ShootParams& p = t.handcoded;
    h.number("kick_speed", p.kick_speed, 0.1, 6.5, "m/s");
    h.boolean("hysteresis", p.hysteresis);
    h.number("lateral_tolerance", p.lateral_tolerance, 0.0, 0.5, "m");
    h.number("heading_tolerance", p.heading_tolerance, 0.0, 1.0, "rad");
    h.number("lateral_exit", p.lateral_exit, 0.0, 0.5, "m");
    h.number("heading_exit", p.heading_exit, 0.0, 1.0, "rad");
    h.number("behind_margin", p.behind_margin, 0.0, 0.5, "m");
    h.number("strike_speed", p.strike_speed, 0.05, 3.5, "m/s");
    h.number("staging_distance", p.staging_distance, 0.0, 1.0, "m");
  }
  {
    const Doc g = section(r, doc, "aim", kAim, empty);
    const double half = 0.5 * t.model.field.goal_width;
    g.number("post_margin", t.aim.post_margin, 0.0, half, "m");
    g.number("reaction_time", t.aim.reaction_time, 0.0, 1.0, "s");
    g.number("enough_margin", t.aim.enough_margin, 0.0, 1.0, "m");
    g.number("switch_margin", t.aim.switch_margin, 0.0, 1.0, "m");
    g.integer("candidates", t.aim.candidates, 2, 1000);
  }
  {
    const Doc g = section(r, doc, "target", kTarget, empty);
    t.target_mode = pass ? tasks::TargetMode::receiver : tasks::TargetMode::center;
    if (auto n = g.node("mode")) {
      const auto mode = tasks::parse_target_mode(r.string(*n, g.at("mode")));
      if (!mode) r.fail(*n, g.at("mode"), fmt::format("not a target mode; allowed: {}", tasks::kTargetModeNames));
      t.target_mode = *mode;
    }
    if (pass != (t.target_mode == tasks::TargetMode::receiver)) {
      throw InputError(fmt::format("{}: task = \"{}\" needs target.mode {}", source, pass ? "pass" : "shoot",
                                   pass ? "receiver" : "center, open_segment or far_corner"));
    }
    const double half = 0.5 * t.model.field.goal_width;
    g.number("y", t.target_y, -half, half, "m");
    g.number("corner_margin", t.corner_margin, 0.0, half, "m");
    g.boolean("lead", t.lead_target);
  }
  {
    const Doc w = section(r, doc, "reward", kReward, empty);
    w.number("goal", t.reward_goal, -100.0, 100.0, "");
    w.number("failure", t.reward_failure, -100.0, 100.0, "");
    w.number("step", t.reward_step, -10.0, 10.0, "");
    w.number("shaping_weight", t.shaping_weight, 0.0, 10.0, "");
    w.number("staging_distance", t.staging_distance, 0.0, 1.0, "m");
  }
  {
    const Doc m = section(r, doc, "mlp", kMlp, empty);
    if (auto n = m.node("hidden")) {
      auto a = n->as_array();
      if (!a || a->size() > 8) r.fail(*n, m.at("hidden"), "expected an array of 0 to 8 layer sizes");
      x.mlp.hidden.clear();
      for (std::size_t i = 0; i < a->size(); ++i) {
        x.mlp.hidden.push_back(static_cast<int>(r.integer_in((*a)[i], fmt::format("mlp.hidden[{}]", i), 1, 4096)));
      }
    }
    m.number("c", x.mlp.c, 1e-3, 100.0, "");
    if (auto n = m.node("output")) {
      const std::string_view o = r.string(*n, m.at("output"));
      if (o == "sigmoid") {
        x.mlp.output = rl::OutputActivation::kSigmoid;
      } else if (o == "linear") {
        x.mlp.output = rl::OutputActivation::kLinear;
      } else {
        r.fail(*n, m.at("output"), "unknown output activation; allowed: sigmoid, linear");
      }
    } else {
      x.mlp.output = rl::OutputActivation::kSigmoid;
    }
    m.integer("seed", x.mlp_seed, 0, std::numeric_limits<std::int64_t>::max());
  }
  rl::LearnerConfig& l = x.learner;
  {
    const Doc d = section(r, doc, "learning", kLearning, empty);
    if (auto n = d.node("algorithm")) {
      const std::string_view a = r.string(*n, d.at("algorithm"));
      if (std::find(std::begin(kLearners), std::end(kLearners), a) == std::end(kLearners)) {
        r.fail(*n, d.at("algorithm"), fmt::format("unknown algorithm; allowed: {}", fmt::join(kLearners, ", ")));
      }
      x.algorithm = std::string(a);
    }
    d.number("gamma", l.gamma, 0.0, 1.0, "");
    d.number("epsilon_start", l.epsilon.start, 0.0, 1.0, "");
    d.number("epsilon_end", l.epsilon.end, 0.0, 1.0, "");
    d.number("epsilon_decay_episodes", l.epsilon.decay_episodes, 0.0, 1e9, "episodes");
    d.number("eta0", l.eta.eta0, 1e-9, 100.0, "");
    d.number("eta_tau", l.eta.tau, 0.0, 1e9, "episodes");
    if (auto n = d.node("backprop")) {
      const std::string_view b = r.string(*n, d.at("backprop"));
      if (b == "batch") {
        l.backprop.mode = rl::BackpropMode::kBatch;
      } else if (b == "sequential") {
        l.backprop.mode = rl::BackpropMode::kSequential;
      } else {
        r.fail(*n, d.at("backprop"), "unknown mode; allowed: batch, sequential");
      }
    }
    d.integer("minibatch", l.backprop.minibatch, 0, 1 << 20);
    d.integer("epochs", l.backprop.epochs, 1, 1000);
    d.number("momentum", l.backprop.momentum, 0.0, 0.999, "");
    if (auto n = d.node("precision")) {
      const std::string_view p = r.string(*n, d.at("precision"));
      try {
        l.backprop.precision = rl::parse_precision(p);
      } catch (const std::invalid_argument&) {
        r.fail(*n, d.at("precision"), "unknown precision; allowed: float64, float32");
      }
    }
    d.integer("episodes_per_round", l.episodes_per_round, 1, 100000);
    d.integer("replay_window", l.replay_window, 1, 10000000);
    d.integer("episodes", l.max_episodes, 1, 100000000);
    d.integer("seed", l.seed, 0, std::numeric_limits<std::int64_t>::max());
  }
  {
    const Doc e = section(r, doc, "evaluation", kEvaluation, empty);
    e.integer("test_seed", l.test_seed, 0, std::numeric_limits<std::int64_t>::max());
    e.integer("test_episodes", x.test_episodes, 1, 1000000);
    l.test_episodes = 200;
    e.integer("during_training", l.test_episodes, 0, 1000000);
    l.eval_every_episodes = 1000;
    e.integer("every", l.eval_every_episodes, 0, 100000000);
  }
  t.shaping_gamma = l.gamma;
  // The learner's own cap sits above the task's timeout, which should end episodes first.
  l.max_steps_per_episode = tasks::ShootTask(x.task).max_world_steps() + 1;
  if (const std::string err = t.validate(); !err.empty()) {
    throw InputError(fmt::format("{}: {}", source, err));
  }
  x.mlp.inputs = tasks::ShootTask(x.task).num_features();
  x.mlp.outputs = x.algorithm == "q_learning" ? tasks::ShootTask(x.task).num_actions() : 1;
  try {
    x.mlp.validate();
    l.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", source, e.what()));
  }
  return x;
}

void use_learner(ExperimentConfig& x, std::string_view algorithm) {
  if (std::find(std::begin(kLearners), std::end(kLearners), algorithm) == std::end(kLearners)) {
    throw InputError(fmt::format("unknown learner '{}'; allowed: {}", algorithm, fmt::join(kLearners, ", ")));
  }
  x.algorithm = std::string(algorithm);
  x.mlp.outputs = algorithm == "q_learning" ? tasks::ShootTask(x.task).num_actions() : 1;
}

rl::LoadedModel load_skill_model(const std::string& path, const ExperimentConfig& x) {
  return rl::load_model(path, skill_shapes(x));
}

std::array<rl::MlpShape, 2> skill_shapes(const ExperimentConfig& x) {
  ExperimentConfig v = x, q = x;
  use_learner(v, "td_value_iteration");
  use_learner(q, "q_learning");
  return {v.mlp, q.mlp};
}

std::string read_experiment_text(const std::string& path) {
  BoundedRead text = read_regular_file(path, kMaxInputFileBytes);
  if (!text.ok()) throw InputError(fmt::format("experiment file '{}' {}", path, text.error));
  return std::move(text.bytes);
}

ExperimentConfig load_experiment_file(const std::string& path, std::string_view variant,
                                      const WorldPreset* world) {
  return parse_experiment(read_experiment_text(path), path, variant, world);
}

sim::ModelParams world_model(const ExperimentConfig& x, const WorldPreset& world) {
  sim::ModelParams p;
  p.field = sim::field_preset(x.field);
  world.apply(p);
  for (const ModelOverride& o : x.world_overrides) set_param(p, *o.param, o.value);
  return p;
}

ExperimentConfig in_world(const ExperimentConfig& x, const WorldPreset& world) {
  ExperimentConfig y = x;
  y.world = world.name;
  y.task.model = world_model(x, world);
  if (const std::string err = y.task.validate(); !err.empty()) {
    throw InputError(fmt::format("{} in world {}: {}", x.source, world.name, err));
  }
  return y;
}

std::string_view default_experiment_text() {
  return kDefaultExperiment;
}

std::span<const ShippedExperiment> shipped_experiments() { return kShipped; }

ExperimentConfig default_experiment(const WorldPreset* world) {
  return parse_experiment(default_experiment_text(), "<embedded exp1_stationary_ball>", {}, world);
}

}  // namespace sslrl::app
