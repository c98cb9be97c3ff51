#include "tasks/shoot_task.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "common/random.hpp"
#include "sim/step.hpp"
#include "sim/vision.hpp"

namespace sslrl::tasks {

using sim::Vec2;
using sim::same_bits;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Streams of derive_seed for an episode's own generators (the start state keeps the seed).
constexpr std::uint64_t kWorldDrawStream = 11;  // the randomised world's parameters
constexpr std::uint64_t kVisionStream = 12;     // camera noise and misses

// The chance that a margin known up to a normal error of deviation `sigma` is positive (with
// sigma 0: whether it is).
double margin_chance(double margin, double sigma) {
  if (sigma <= 0.0) return margin >= 0.0 ? 1.0 : 0.0;
  return 0.5 * std::erfc(-margin / (sigma * std::sqrt(2.0)));
}
}  // namespace

std::string_view outcome_name(int outcome) { return outcome_name(outcome, false); }

std::string_view outcome_name(int outcome, bool pass) {
  switch (outcome) {
    case kNone: return "none";
    case kGoal: return pass ? "received" : "goal";
    case kMissed: return "missed";
    case kBallLost: return "ball_lost";
    case kPushed: return "pushed";
    case kTimeout: return "timeout";
    case kSaved: return "saved";
    case kTooFast: return "too_fast";
    case rl::kOutcomeTruncated: return "truncated";
    default: return "unknown";
  }
}

std::string_view to_string(TargetMode mode) {
  switch (mode) {
    case TargetMode::center: return "center";
    case TargetMode::open_segment: return "open_segment";
    case TargetMode::far_corner: return "far_corner";
    case TargetMode::best_gap: return "best_gap";
    case TargetMode::receiver: return "receiver";
  }
  return "?";
}

std::optional<TargetMode> parse_target_mode(std::string_view name) {
  for (TargetMode m : {TargetMode::center, TargetMode::open_segment, TargetMode::far_corner,
                       TargetMode::best_gap, TargetMode::receiver}) {
    if (name == to_string(m)) return m;
  }
  return std::nullopt;
}

std::string_view to_string(OpponentModel m) {
  switch (m) {
    case OpponentModel::still: return "still";
    case OpponentModel::constant_velocity: return "constant_velocity";
    case OpponentModel::ball_goal_line: return "ball_goal_line";
    case OpponentModel::intercept: return "intercept";
  }
  return "?";
}

std::optional<OpponentModel> parse_opponent_model(std::string_view name) {
  for (OpponentModel m : {OpponentModel::still, OpponentModel::constant_velocity, OpponentModel::ball_goal_line,
                          OpponentModel::intercept}) {
    if (name == to_string(m)) return m;
  }
  return std::nullopt;
}

std::string ShootTaskConfig::validate() const {
  auto bad = [](std::string_view key, double v, std::string_view range) {
    return fmt::format("{} = {} is out of range {}", key, v, range);
  };
  if (decision_steps < 1 || decision_steps > 600) return bad("decision_steps", decision_steps, "[1, 600]");
  if (max_decisions < 1 || max_decisions > 100000) return bad("max_decisions", max_decisions, "[1, 100000]");
  if (replan_steps < 0 || replan_steps > decision_steps) {
    return bad("replan_steps", replan_steps, fmt::format("[0, {}] (decision_steps)", decision_steps));
  }
  if (train_replan_steps < 0 || train_replan_steps > decision_steps) {
    return bad("train_replan_steps", train_replan_steps, fmt::format("[0, {}] (decision_steps)", decision_steps));
  }
  if (!(d_max > 0.0 && d_max <= 20.0)) return bad("d_max", d_max, "(0, 20] m");
  if (!(shot_timeout > 0.0 && shot_timeout <= 60.0)) return bad("shot_timeout", shot_timeout, "(0, 60] s");
  if (!(kick_speed > 0.0 && kick_speed <= 6.5)) return bad("kick_speed", kick_speed, "(0, 6.5] m/s");
  if (directions_deg.empty() || speeds.empty() || omegas.empty()) {
    return "directions_deg, speeds and omegas must each list at least one value";
  }
  for (double v : speeds) {
    if (!(v >= 0.0 && v <= model.robot.max_speed)) return bad("speeds[]", v, fmt::format("[0, {}] m/s (robot.max_speed)", model.robot.max_speed));
  }
  for (double w : omegas) {
    if (!(std::abs(w) <= model.robot.max_angular_speed)) return bad("omegas[]", w, fmt::format("[-{0}, {0}] rad/s", model.robot.max_angular_speed));
  }
  for (double d : directions_deg) {
    if (!(d >= -360.0 && d <= 360.0)) return bad("directions_deg[]", d, "[-360, 360] deg");
  }
  const double half_l = 0.5 * model.field.length;
  const double half_w = 0.5 * model.field.width;
  auto check_range = [&](std::string_view key, Range r, double lo, double hi) -> std::string {
    if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi && r.lo >= lo && r.hi <= hi)) {
      return fmt::format("{} = [{}, {}] must be an interval inside [{}, {}]", key, r.lo, r.hi, lo, hi);
    }
    return {};
  };
  for (const std::string& e :
       {check_range("ball_x", ball_x, -half_l, half_l), check_range("ball_y", ball_y, -half_w, half_w),
        check_range("agent_distance", agent_distance, model.robot.radius + model.ball.radius + 0.01, d_max),
        check_range("agent_bearing_deg", agent_bearing_deg, -180, 180),
        check_range("agent_heading_deg", agent_heading_deg, -180, 180)}) {
    if (!e.empty()) return e;
  }
  for (const std::string& e :
       {check_range("ball_speed", ball_speed, 0.0, 6.5), check_range("ball_direction_deg", ball_direction_deg, -180, 180),
        check_range("keeper_spot_y", keeper_spot_y, -0.5 * model.field.goal_width, 0.5 * model.field.goal_width),
        check_range("receiver_distance", receiver_distance, 0.3, model.field.length),
        check_range("receiver_bearing_deg", receiver_bearing_deg, -180, 180)}) {
    if (!e.empty()) return e;
  }
  if (!(rho >= 0.0 && rho <= 2.0)) return bad("rho", rho, "[0, 2]");
  if (!(corner_margin >= 0.0 && corner_margin < 0.5 * model.field.goal_width)) {
    return bad("corner_margin", corner_margin, fmt::format("[0, {}) m (half the goal)", 0.5 * model.field.goal_width));
  }
  if (keeper_delay_ms < 0 || keeper_delay_ms > 200) return bad("keeper_delay_ms", keeper_delay_ms, "[0, 200] ms");
  if (!(keeper.line_offset >= 0.0 && keeper.line_offset <= 1.0)) return bad("keeper.line_offset", keeper.line_offset, "[0, 1] m");
  if (!(keeper.react_speed >= 0.0 && keeper.react_speed <= 6.5)) return bad("keeper.react_speed", keeper.react_speed, "[0, 6.5] m/s");
  if (!(keeper.motion.max_speed > 0.0 && keeper.motion.max_speed <= model.robot.max_speed)) {
    return bad("keeper.max_speed", keeper.motion.max_speed, fmt::format("(0, {}] m/s (robot.max_speed)", model.robot.max_speed));
  }
  const bool pass = target_mode == TargetMode::receiver;
  if (pass && keeper.kind != skills::KeeperKind::none) return "a pass (target mode receiver) has no goalkeeper";
  if ((target_mode == TargetMode::open_segment || target_mode == TargetMode::far_corner ||
       target_mode == TargetMode::best_gap) &&
      keeper.kind == skills::KeeperKind::none) {
    return fmt::format("target mode {} needs a goalkeeper (open_segment, far_corner and best_gap aim past one)",
                       to_string(target_mode));
  }
  if (target_mode == TargetMode::open_segment && keeper.kind != skills::KeeperKind::static_spot) {
    return "target mode open_segment needs the static goalkeeper (the gap must not move)";
  }
  if (!(receive_radius > model.robot.radius && receive_radius <= 1.0)) {
    return bad("receive_radius", receive_radius, fmt::format("({}, 1] m (beyond the robot's body)", model.robot.radius));
  }
  if (!(receive_max_speed > 0.0 && receive_max_speed <= 6.5)) return bad("receive_max_speed", receive_max_speed, "(0, 6.5] m/s");
  if (!(pass_arrival_speed >= 0.0 && pass_arrival_speed <= receive_max_speed)) {
    return bad("pass_arrival_speed", pass_arrival_speed, fmt::format("[0, {}] m/s (receive_max_speed)", receive_max_speed));
  }
  if (!(std::abs(target_y) <= 0.5 * model.field.goal_width)) {
    return bad("target_y", target_y, fmt::format("[-{0}, {0}] m (inside the goal)", 0.5 * model.field.goal_width));
  }
  if (!(opponent_reaction >= 0.0 && opponent_reaction <= 1.0)) return bad("opponent_reaction", opponent_reaction, "[0, 1] s");
  if (!(shot_angle_sigma >= 0.0 && shot_angle_sigma <= 0.5)) return bad("shot_angle_sigma", shot_angle_sigma, "[0, 0.5] rad");
  if (!(shot_timing_sigma >= 0.0 && shot_timing_sigma <= 0.5)) return bad("shot_timing_sigma", shot_timing_sigma, "[0, 0.5] s");
  if (!(shot_keeper_sigma >= 0.0 && shot_keeper_sigma <= 1.0)) return bad("shot_keeper_sigma", shot_keeper_sigma, "[0, 1] m");
  if (!(shot_contact_sigma >= 0.0 && shot_contact_sigma <= 0.1)) return bad("shot_contact_sigma", shot_contact_sigma, "[0, 0.1] m");
  if (!(still_ball_speed >= 0.0 && still_ball_speed <= 1.0)) return bad("still_ball_speed", still_ball_speed, "[0, 1] m/s");
  if (!(shot_velocity_sigma >= 0.0 && shot_velocity_sigma <= 2.0)) {
    return bad("shot_velocity_sigma", shot_velocity_sigma, "[0, 2] m/s");
  }
  if (!(aim.post_margin >= 0.0 && aim.post_margin < 0.5 * model.field.goal_width)) {
    return bad("aim.post_margin", aim.post_margin, fmt::format("[0, {}) m (half the goal)", 0.5 * model.field.goal_width));
  }
  if (!(aim.reaction_time >= 0.0 && aim.reaction_time <= 1.0)) return bad("aim.reaction_time", aim.reaction_time, "[0, 1] s");
  if (aim.candidates < 2 || aim.candidates > 1000) return bad("aim.candidates", aim.candidates, "[2, 1000]");
  if (!(handcoded.kick_speed > 0.0 && handcoded.kick_speed <= 6.5)) {
    return bad("handcoded.kick_speed", handcoded.kick_speed, "(0, 6.5] m/s");
  }
  for (const WorldRandomization::Entry& r : randomize.entries) {
    if (!r.param) return "randomize: an entry without a parameter";
    if (r.param->section == "field" || r.param->section == "timing") {
      return fmt::format("randomize.{}: field and timing parameters are not drawn", r.param->name());
    }
    if (!(r.range.lo <= r.range.hi && r.range.lo >= r.param->min && r.range.hi <= r.param->max)) {
      return fmt::format("randomize.{} = [{}, {}] must be an interval inside {}", r.param->name(), r.range.lo,
                         r.range.hi, r.param->range_text());
    }
  }
  if (const std::string e = tracker.validate(); !e.empty()) return e;
  if (std::string e = sim::validate(agent_model); !e.empty()) return "agent model: " + e;
  return sim::validate(model);
}

namespace {

std::atomic<std::uint64_t> next_task_id{1};

// The keeper's command as predict() assumes it before a kick is a function of where the keeper
// and the ball are (ShootTask::other_follows_positions). The |A| clones of a look-ahead start
// from one plan, and while their control steps are free (sim::step's closed form) their keeper
// and ball move alike, whatever the agent does: step by step they meet the same positions. So
// each thread keeps that free path of the last plan it predicted from, keeper and ball
// positions with the command at each control step, and a clone whose keeper and ball have
// those very bits at that step takes the command instead of working it out: the same bits.
struct OtherPath {
  struct Step {
    Vec2 keeper;
    Vec2 ball;
    sim::RobotCommand command;
  };
  std::uint64_t task = 0;  // ShootTask::id_ of the steps; 0: none yet
  int steps = 0;
  std::array<Step, 64> at{};
};

OtherPath& thread_other_path() {
  thread_local OtherPath path;
  return path;
}

}  // namespace

ShootTask::ShootTask(ShootTaskConfig config, bool randomize_worlds)
    : config_(std::move(config)), id_(next_task_id++), randomize_(randomize_worlds && !config_.randomize.empty()) {
  // The agent knows the field it plays on; the rest of its model is its own. It plans with
  // the nominal kick (no kick noise: the agent's model is deterministic).
  config_.agent_model.field = config_.model.field;
  config_.agent_model.timing = config_.model.timing;
  config_.agent_model.kicker.speed_noise = 0.0;
  config_.agent_model.kicker.weak_kick_rate = 0.0;
  config_.agent_model.vision = sim::VisionParams{};
  if (const std::string e = config_.validate(); !e.empty()) throw std::invalid_argument(e);
  model_ = sim::make_model(config_.model);
  agent_model_ = sim::make_model(config_.agent_model);
  agent_model_.free_motion = config_.free_motion;
  for (double d : config_.directions_deg) {
    for (double v : config_.speeds) {
      for (double w : config_.omegas) actions_.push_back({d * kDegToRad, v, w});
    }
  }
  if (config_.include_turn_in_place) {
    for (double w : config_.omegas) actions_.push_back({0.0, 0.0, w});
  }
  feature_names_ = {"D/D_max", "cos_alpha", "sin_alpha", "cos_beta", "sin_beta",
                    "v_along/v_max", "v_across/v_max", "omega/omega_max", "x_line/D_max", "y_line/D_max",
                    "ball_forward/D_max", "ball_left/D_max"};
  if (moving_ball()) {
    feature_names_.insert(feature_names_.end(), {"vb_along/v_ref", "vb_across/v_ref"});
    if (config_.lead_target) feature_names_.emplace_back("aim_shift/half_goal");
  }
  if (has_keeper()) feature_names_.insert(feature_names_.end(), {"keeper_y_vs_target/half_goal", "keeper_vy/v_max"});
  if (config_.time_input) feature_names_.emplace_back("time_left/n_max");
}

std::optional<perception::RobotId> ShootTask::other_id() const {
  if (has_keeper()) return kKeeperId;
  if (is_pass()) return kReceiverId;
  return std::nullopt;
}

sim::ModelParams ShootTask::draw_world(std::uint64_t seed) const {
  sim::ModelParams p = config_.model;
  if (!randomize_) return p;
  sim::Rng rng(derive_seed(seed, kWorldDrawStream, 0));
  for (const WorldRandomization::Entry& r : config_.randomize.entries) {
    double v = rng.uniform(r.range.lo, r.range.hi);
    if (r.param->is_integer()) v = std::floor(v + 0.5);
    sim::set_param(p, *r.param, v);
  }
  if (const std::string e = sim::validate(p); !e.empty()) {
    throw std::invalid_argument("a randomised world is not a valid model: " + e);
  }
  return p;
}

// ---------------------------------------------------------------------------------------
// The world

ShootEpisode ShootTask::reset(std::uint64_t seed) const {
  ShootEpisode e;
  e.seed_ = seed;
  const sim::ModelParams params = draw_world(seed);
  e.model_ = randomize_ ? sim::make_model(params) : model_;
  const sim::Model& m = e.model_;
  e.world_ = sim::make_state(seed);
  sim::State& w = e.world_;
  sim::Rng& rng = w.rng;
  const ShootTaskConfig& c = config_;
  const Vec2 ball{rng.uniform(c.ball_x.lo, c.ball_x.hi), rng.uniform(c.ball_y.lo, c.ball_y.hi)};
  const double margin = m.robot.radius + 0.02;
  const Vec2 lo = m.wall_min + Vec2{margin, margin};
  const Vec2 hi = m.wall_max - Vec2{margin, margin};
  const double goal_x = 0.5 * m.field.length;
  // The other robot first: the target depends on it.
  Vec2 other;
  double other_heading = 0.0;
  if (has_keeper()) {
    const double max_y = skills::keeper_max_y(m);
    e.keeper_spot_y_ = std::clamp(rng.uniform(c.keeper_spot_y.lo, c.keeper_spot_y.hi), -max_y, max_y);
    const double y = c.keeper.kind == skills::KeeperKind::static_spot ? e.keeper_spot_y_
                                                                      : skills::dynamic_keeper_y(m, c.keeper, ball);
    other = {skills::keeper_line_x(m, c.keeper), y};
    other_heading = kPi;
  } else if (is_pass()) {
    for (int attempt = 0;; ++attempt) {
      const double dist = rng.uniform(c.receiver_distance.lo, c.receiver_distance.hi);
      const double bearing = rng.uniform(c.receiver_bearing_deg.lo, c.receiver_bearing_deg.hi) * kDegToRad;
      other = ball + sim::unit_from_angle(bearing) * dist;
      const bool inside = other.x > lo.x && other.x < hi.x && other.y > lo.y && other.y < hi.y &&
                          other.x < goal_x - margin;
      if (inside || attempt > 1000) break;
    }
    other_heading = std::atan2(ball.y - other.y, ball.x - other.x);  // facing the ball
  }
  w.ball.pos = ball;
  sim::add_robot(w, sim::Team::blue, 0, {}, 0.0);  // the agent, placed below
  if (has_keeper()) {
    sim::add_robot(w, sim::Team::yellow, 0, other, other_heading);
  } else if (is_pass()) {
    sim::add_robot(w, sim::Team::blue, 1, other, other_heading);
  }
  // The line the agent is placed on: from the ball to the target as the start shows it.
  Vec2 start_target{goal_x, c.target_y};
  const double half_goal = 0.5 * m.field.goal_width;
  switch (c.target_mode) {
    case TargetMode::center: break;
    case TargetMode::open_segment: {
      const double ky = other.y, r = m.robot.radius;
      const double low = (ky - r) - (-half_goal), high = half_goal - (ky + r);
      start_target.y = low > high ? 0.5 * (-half_goal + ky - r) : 0.5 * (ky + r + half_goal);
      break;
    }
    case TargetMode::far_corner:
    case TargetMode::best_gap: start_target.y = (other.y > 0.0 ? -1.0 : 1.0) * (half_goal - c.corner_margin); break;
    case TargetMode::receiver: start_target = other; break;
  }
  const Vec2 u = (start_target - ball) / sim::norm(start_target - ball);
  Vec2 agent;
  // Draw until the agent stands inside the walls, clear of the goal; bearing 0 is straight
  // behind the ball on the ball-target line.
  for (int attempt = 0;; ++attempt) {
    const double dist = rng.uniform(c.agent_distance.lo, c.agent_distance.hi);
    const double bearing = rng.uniform(c.agent_bearing_deg.lo, c.agent_bearing_deg.hi) * kDegToRad;
    agent = ball - sim::rotate(u, bearing) * dist;
    const bool inside = agent.x > lo.x && agent.x < hi.x && agent.y > lo.y && agent.y < hi.y &&
                        agent.x < 0.5 * m.field.length - margin;
    if (inside || attempt > 1000) break;
  }
  const double heading = rng.uniform(c.agent_heading_deg.lo, c.agent_heading_deg.hi) * kDegToRad;
  w.robots[kAgent].pos = agent;
  w.robots[kAgent].heading = sim::wrap_angle(heading);
  Vec2 ball_vel{};
  if (moving_ball()) {
    // The ball must stay in play if nobody touches it: its rolling path ends at least
    // kInPlayMargin inside the field lines (so not in the goal either). Directions are drawn
    // until one does; if none of 100 does, the last is kept at the highest speed that does.
    constexpr double kInPlayMargin = 0.3;  // m
    const Vec2 lo_play{-goal_x + kInPlayMargin, -0.5 * m.field.width + kInPlayMargin};
    const Vec2 hi_play{goal_x - kInPlayMargin, 0.5 * m.field.width - kInPlayMargin};
    auto stays_in_play = [&](Vec2 dir, double speed) {
      const sim::BallState b{ball, dir * speed, speed};
      const Vec2 stop = ball + dir * sim::ball_stopping_distance(m.ball, b);
      return stop.x > lo_play.x && stop.x < hi_play.x && stop.y > lo_play.y && stop.y < hi_play.y;
    };
    double speed = c.rho * rng.uniform(c.ball_speed.lo, c.ball_speed.hi);
    const double psi = std::atan2(u.y, u.x);
    Vec2 dir_u;
    bool ok = false;
    for (int attempt = 0; attempt < 100 && !ok; ++attempt) {
      double dir = rng.uniform(c.ball_direction_deg.lo, c.ball_direction_deg.hi) * kDegToRad;
      if (rng.below(2) == 1) dir = -dir;
      dir_u = sim::unit_from_angle(psi + dir);
      ok = stays_in_play(dir_u, speed);
    }
    if (!ok) {  // bisect the speed: stays_in_play is monotonic in it along a fixed direction
      double lo_s = 0.0, hi_s = speed;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo_s + hi_s);
        (stays_in_play(dir_u, mid) ? lo_s : hi_s) = mid;
      }
      speed = lo_s;
    }
    ball_vel = dir_u * speed;
  }
  sim::place_ball(m, w, ball, ball_vel);

  e.vision_rng_ = sim::Rng(derive_seed(seed, kVisionStream, 0));
  prime_perception(e);
  return e;
}

void ShootTask::prime_perception(Episode& e) const {
  // The robots' software has been watching before the episode starts: frames of the start
  // scene (the ball on its line, as if it had been rolling; the robots still) for the longest
  // delay and 0.2 s more, so that every tracker starts with the scene and the ball's velocity.
  const sim::Model& m = e.model_;
  const double latency = m.vision.latency;
  const double keeper_delay = 1e-3 * config_.keeper_delay_ms;
  e.agent_ = perception::Perceiver(config_.tracker, latency,
                                   perception::SelfTracker(agent_model_.robot, agent_model_.timing, kAgentId));
  e.keeper_ = perception::Perceiver(config_.tracker, latency + keeper_delay,
                                    perception::SelfTracker(model_.robot, model_.timing, kKeeperId));
  e.link_ = perception::VisionLink(latency + keeper_delay + 2.0 * m.timing.dt);
  const double now = e.time();
  const int pre = static_cast<int>(std::ceil((latency + keeper_delay + 0.2) / m.timing.dt));
  std::array<sim::CameraFrame, sim::kMaxCameras> frames;
  for (int k = -pre; k <= 0; ++k) {
    const double dt = k * m.timing.dt;
    sim::State past = e.world_;
    past.ball.pos = e.world_.ball.pos + e.world_.ball.vel * dt;
    const int n = sim::capture(m, past, now + dt, e.frame_number_++, e.vision_rng_, frames);
    for (int i = 0; i < n; ++i) e.link_.push(frames[static_cast<std::size_t>(i)]);
  }
  e.agent_.catch_up(e.link_, now);
  e.keeper_.catch_up(e.link_, now);
}

void ShootTask::restart(Episode& e, const sim::State& world) const {
  e.world_ = world;
  e.decisions_ = 0;
  e.elapsed_steps_ = 0;
  e.outcome_ = kNone;
  e.goal_step_ = -1;
  prime_perception(e);
}

void ShootTask::perceive(Episode& e) const {
  std::array<sim::CameraFrame, sim::kMaxCameras> frames;
  const double now = e.time();
  const int n = sim::capture(e.model_, e.world_, now, e.frame_number_++, e.vision_rng_, frames);
  for (int i = 0; i < n; ++i) e.link_.push(frames[static_cast<std::size_t>(i)]);
  e.agent_.catch_up(e.link_, now);
  if (has_keeper()) e.keeper_.catch_up(e.link_, now);
}

sim::RobotCommand ShootTask::keeper_command(Episode& e) const {
  // The keeper's software: its (late) frames, its own commands, its model of its robot.
  const sim::RobotCommand c = skills::goalkeeper(model_, e.keeper_belief(), kKeeperId, config_.keeper, e.keeper_spot_y_);
  e.keeper_.sent(e.time(), c);
  return c;
}

template <class OthersFn, class AfterFn>
int ShootTask::play_out(const sim::Model& m, sim::State& w, std::int32_t& goal_step, OthersFn&& others,
                        AfterFn&& after) const {
  const int max_steps = static_cast<int>(config_.shot_timeout / m.timing.dt);
  bool keeper_touched = false;
  const int failed = [&] {
    // The agent stands still, kicker off; `others` sets the same robots' commands every step
    // (built once: 32 robots' commands are 1.3 KB to clear).
    sim::Commands commands;
    for (int i = 0; i < max_steps; ++i) {
      others(commands, i);
      const Vec2 before = w.ball.pos;
      const double speed_before = sim::norm(w.ball.vel);
      const sim::StepEvents ev = sim::step(m, w, commands);
      after(ev);
      if (is_pass()) {
        // Received if the ball's path this step came within the radius of the receiver.
        const Vec2 r = w.robots[kOther].pos;
        const Vec2 seg = w.ball.pos - before;
        const double len2 = sim::dot(seg, seg);
        const double t = len2 > 0.0 ? std::clamp(sim::dot(r - before, seg) / len2, 0.0, 1.0) : 0.0;
        if (sim::norm(before + seg * t - r) <= config_.receive_radius) {
          if (speed_before > config_.receive_max_speed) return static_cast<int>(kTooFast);
          goal_step = static_cast<std::int32_t>(w.step);
          return static_cast<int>(kGoal);
        }
      }
      for (const sim::Event& ev_i : ev) {
        if (ev_i.type == sim::EventType::collision && ev_i.collision == sim::CollisionKind::ball_robot &&
            ev_i.robot == kOther && has_keeper()) {
          keeper_touched = true;
        }
      }
      if (const sim::Event* g = ev.find(sim::EventType::goal)) {
        if (g->side > 0 && !is_pass()) {
          goal_step = static_cast<std::int32_t>(w.step);
          return static_cast<int>(kGoal);
        }
        return static_cast<int>(kMissed);  // own goal, or a pass into the goal
      }
      if (ev.has(sim::EventType::ball_out)) return static_cast<int>(kMissed);
      if (sim::norm(w.ball.vel) < config_.stopped_speed) return static_cast<int>(kMissed);
    }
    return static_cast<int>(kMissed);
  }();
  return failed == kMissed && keeper_touched ? kSaved : failed;
}

template <class AgentFn, class OthersFn, class AfterFn>
int ShootTask::run_decision(const sim::Model& m, sim::State& w, std::int32_t& goal_step, int steps, AgentFn&& agent,
                            OthersFn&& others, AfterFn&& after, bool held) const {
  int outcome = kNone;
  const bool skip_free = held && m.free_motion == sim::FreeMotion::closed_form;
  sim::Commands commands;  // the agent's and the others' are set every step; the rest stay idle
  for (int k = 0; k < steps && outcome == kNone; ++k) {
    commands.robot[kAgent] = agent(k);
    others(commands, -1);
    if (skip_free) {
      k += sim::advance_free(m, w, commands, steps - k);
      if (k == steps) break;
    }
    const sim::StepEvents ev = sim::step(m, w, commands);
    after(ev);
    bool kicked = false;
    bool pushed = false;
    for (const sim::Event& e : ev) {
      if (e.type == sim::EventType::kick && e.robot == kAgent) kicked = true;
      // A touch with the body pushes the ball; the kicker plate meeting the ball outside the
      // kickable box is a touch an SSL robot makes all the time (with its dribbler), so it only
      // fails the episode when config says so.
      if (e.type == sim::EventType::collision && e.collision == sim::CollisionKind::ball_robot &&
          e.robot == kAgent && (e.front == 0 || config_.plate_touch_fails)) {
        pushed = true;
      }
    }
    if (kicked) {
      outcome = play_out(m, w, goal_step, others, after);
    } else if (pushed) {
      outcome = kPushed;
    } else if (ev.has(sim::EventType::goal) || ev.has(sim::EventType::ball_out)) {
      outcome = kBallLost;  // the ball left play without the agent's kick
    }
  }
  return outcome;
}

int ShootTask::judge_end_of_decision(const sim::State& w, int elapsed_steps) const {
  if (sim::norm(w.ball.pos - w.robots[kAgent].pos) > config_.d_max) return kBallLost;
  if (elapsed_steps >= config_.max_decisions * config_.decision_steps) return kTimeout;
  return kNone;
}

int ShootTask::max_world_steps() const {
  const int n = config_.max_decisions * config_.decision_steps;
  return (n + replan_steps() - 1) / replan_steps();
}

template <class AgentFn>
rl::Transition ShootTask::world_decision(Episode& e, AgentFn&& agent, const FrameObserver* on_frame) const {
  rl::Transition t;
  if (e.outcome_ != kNone) {  // stepping a finished episode changes nothing
    t.terminal = true;
    t.outcome = e.outcome_;
    return t;
  }
  const bool shaping = config_.shaping_weight != 0.0;
  const double phi_before = shaping ? potential(plan(view(e))) : 0.0;
  auto others = [&](sim::Commands& commands, int) {
    if (has_keeper()) commands.robot[kOther] = keeper_command(e);
  };
  auto after = [&](const sim::StepEvents& ev) {
    perceive(e);
    if (on_frame) (*on_frame)(e.world_, ev);
  };
  // The agent's software remembers what it sends (perception/self_tracker.hpp).
  auto sent = [&](int k) {
    const sim::RobotCommand c = agent(k);
    e.agent_.sent(e.time(), c);
    return c;
  };
  const std::uint64_t before = e.world_.step;
  int outcome = run_decision(e.model_, e.world_, e.goal_step_, replan_steps(), sent, others, after);
  ++e.decisions_;
  e.elapsed_steps_ += static_cast<std::int32_t>(e.world_.step - before);
  if (outcome == kNone) outcome = judge_end_of_decision(e.world_, e.elapsed_steps_);
  e.outcome_ = outcome;
  t.outcome = outcome;
  t.terminal = outcome != kNone;
  t.reward = outcome == kNone ? config_.reward_step : outcome == kGoal ? config_.reward_goal : config_.reward_failure;
  if (shaping) {
    const double phi_after = t.terminal ? 0.0 : potential(plan(view(e)));
    t.reward += config_.shaping_gamma * phi_after - phi_before;
  }
  return t;
}

rl::Transition ShootTask::step(Episode& e, int action) const {
  const sim::RobotCommand cmd = command(action, kick_speed_for(plan(view(e))));
  return world_decision(e, [&](int) { return cmd; }, nullptr);
}

rl::Transition ShootTask::step(Episode& e, int action, const FrameObserver& on_frame) const {
  const sim::RobotCommand cmd = command(action, kick_speed_for(plan(view(e))));
  return world_decision(e, [&](int) { return cmd; }, &on_frame);
}

rl::Transition ShootTask::step(Episode& e, const VelocityAction& action) const {
  const sim::RobotCommand cmd = velocity_command(action, kick_speed_for(plan(view(e))));
  return world_decision(e, [&](int) { return cmd; }, nullptr);
}

rl::Transition ShootTask::step(Episode& e, HandcodedAgent& agent, const FrameObserver* on_frame) const {
  return world_decision(e, [&](int) { return agent(view(e)); }, on_frame);
}

// ---------------------------------------------------------------------------------------
// The agent

AgentView ShootTask::view(const Episode& e) const {
  return AgentView{e.agent_.belief(e.time()), e.elapsed_steps_};
}

ShootPlan ShootTask::plan(const AgentView& v) const {
  ShootPlan p;
  const sim::Model& m = agent_model_;
  p.world = sim::make_state(0);
  p.elapsed_steps = v.elapsed_steps;
  const perception::Belief& b = v.belief;
  auto add = [&](perception::RobotId id, const perception::RobotBelief* r, Vec2 fallback, double heading) {
    if (r) {
      sim::add_robot(p.world, id.team, id.id, r->pos, r->heading, r->vel, r->omega);
    } else {
      sim::add_robot(p.world, id.team, id.id, fallback, heading);
    }
  };
  const perception::RobotBelief* me = b.robot(kAgentId.team, kAgentId.id);
  add(kAgentId, me, {}, 0.0);
  if (has_keeper()) {
    add(kKeeperId, b.robot(kKeeperId.team, kKeeperId.id), {skills::keeper_line_x(m, config_.keeper), 0.0}, kPi);
  } else if (is_pass()) {
    add(kReceiverId, b.robot(kReceiverId.team, kReceiverId.id), {}, 0.0);
  }
  // The ball where the agent believes it is (its last estimate if it is not seen now);
  // a moving ball is taken to roll, one slower than still_ball_speed to lie still.
  const bool rolling = b.ball.valid && sim::norm(b.ball.vel) >= config_.still_ball_speed;
  sim::place_ball(m, p.world, b.ball.pos, rolling ? b.ball.vel : Vec2{});
  update_target(p);
  if (config_.shaping_weight != 0.0) potential_of(p);  // shared by the look-ahead's clones
  return p;
}

void ShootTask::update_target(Plan& p) const {
  const ShootTaskConfig& c = config_;
  const sim::Model& m = agent_model_;
  const double goal_x = 0.5 * m.field.length;
  const double half_goal = 0.5 * m.field.goal_width;
  Vec2 t{goal_x, c.target_y};
  const Vec2 ball = p.world.ball.pos;
  switch (c.target_mode) {
    case TargetMode::center: break;
    case TargetMode::open_segment: {
      // Gaps between the posts and the keeper's body (seen where the keeper stands).
      const double ky = p.world.robots[kOther].pos.y;
      const double r = m.robot.radius;
      const double low = (ky - r) - (-half_goal);
      const double high = half_goal - (ky + r);
      t.y = low > high ? 0.5 * (-half_goal + ky - r) : 0.5 * (ky + r + half_goal);
      break;
    }
    case TargetMode::far_corner: {
      const double ky = p.world.robots[kOther].pos.y;
      const double side = ky > 0.0 ? -1.0 : 1.0;
      t.y = side * (half_goal - c.corner_margin);
      break;
    }
    case TargetMode::best_gap: {
      const sim::RobotState& k = p.world.robots[kOther];
      perception::RobotBelief kb;
      kb.valid = true;
      kb.pos = k.pos;
      kb.vel = k.vel;
      kb.heading = k.heading;
      t = skills::best_gap_target(m, ball, c.kick_speed, &kb, c.aim);
      break;
    }
    case TargetMode::receiver: t = p.world.robots[kOther].pos; break;
  }
  p.base_target = t;
  p.target = t;
  p.kick_speed = c.kick_speed;
  if (is_pass() && c.pass_arrival_speed > 0.0) {
    p.kick_speed = skills::pass_kick_speed(m, std::max(0.0, sim::norm(t - ball) - c.receive_radius),
                                           c.pass_arrival_speed, m.kicker.max_kick_speed);
  }
  if (c.lead_target) {
    const Vec2 line = t - ball;
    const double dist = sim::norm(line);
    if (dist > 1e-9) {
      const Vec2 n = sim::perp(line / dist);
      const double sideways = sim::dot(p.world.ball.vel, n);
      p.target = t - n * (sideways * dist / p.kick_speed);
    }
  }
}

double ShootTask::kick_speed_for(const Plan& p) const { return p.kick_speed > 0.0 ? p.kick_speed : config_.kick_speed; }

sim::RobotCommand ShootTask::command(int action, double kick_speed) const {
  const Action& a = actions_[static_cast<std::size_t>(action)];
  sim::RobotCommand cmd;
  cmd.frame = sim::VelocityFrame::robot;
  cmd.velocity = sim::unit_from_angle(a.direction) * a.speed;
  cmd.omega = a.omega;
  cmd.kick = sim::KickMode::auto_kick;
  cmd.kick_speed = kick_speed;
  return cmd;
}

sim::RobotCommand ShootTask::velocity_command(const VelocityAction& a, double kick_speed) const {
  if (!std::isfinite(a.vx) || !std::isfinite(a.vy) || !std::isfinite(a.omega)) {
    throw std::invalid_argument("velocity action: vx, vy and omega must be finite numbers");
  }
  const sim::RobotParams& r = agent_model_.robot;
  Vec2 v{a.vx, a.vy};
  const double speed = sim::norm(v);
  if (speed > r.max_speed) v = v * (r.max_speed / speed);
  sim::RobotCommand cmd;
  cmd.frame = sim::VelocityFrame::robot;
  cmd.velocity = v;
  cmd.omega = std::clamp(a.omega, -r.max_angular_speed, r.max_angular_speed);
  cmd.kick = sim::KickMode::auto_kick;
  cmd.kick_speed = kick_speed;
  return cmd;
}

sim::RobotCommand ShootTask::predicted_other(const sim::State& w, double since_kick) const {
  sim::RobotCommand cmd;
  cmd.frame = sim::VelocityFrame::field;
  if (!has_keeper()) return cmd;  // a receiver stands still
  const sim::Model& m = agent_model_;
  const sim::RobotState& k = w.robots[kOther];
  switch (config_.opponent_model) {
    case OpponentModel::still: return cmd;
    case OpponentModel::constant_velocity: cmd.velocity = k.vel; return cmd;
    case OpponentModel::ball_goal_line:
    case OpponentModel::intercept: break;
  }
  // The keeper keeps its x; it goes to the ball-goal line there, or (intercept, once the shot
  // is `opponent_reaction` old) to where the ball will cross its x.
  const double goal_x = 0.5 * m.field.length;
  const double max_y = skills::keeper_max_y(m);
  const Vec2 ball = w.ball.pos;
  double y;
  const double dx = goal_x - ball.x;
  y = dx > 1e-6 ? ball.y * (goal_x - k.pos.x) / dx : ball.y;
  if (config_.opponent_model == OpponentModel::intercept && since_kick >= config_.opponent_reaction &&
      w.ball.vel.x > 0.0 && ball.x < k.pos.x) {
    y = ball.y + w.ball.vel.y * (k.pos.x - ball.x) / w.ball.vel.x;
  }
  y = std::clamp(y, -max_y, max_y);
  const double d = y - k.pos.y;
  const double speed = std::min(m.robot.max_speed, std::sqrt(2.0 * m.robot.max_acceleration * std::abs(d)));
  cmd.velocity = {0.0, d >= 0.0 ? speed : -speed};
  return cmd;
}

bool ShootTask::other_follows_positions() const {
  // With since_kick < 0 the intercepting keeper's kick branch never runs (opponent_reaction >= 0).
  return has_keeper() && (config_.opponent_model == OpponentModel::ball_goal_line ||
                          config_.opponent_model == OpponentModel::intercept);
}

rl::Transition ShootTask::predict(Plan& p, int action) const {
  rl::Transition t;
  if (p.outcome != kNone) {
    t.terminal = true;
    t.outcome = p.outcome;
    return t;
  }
  const bool shaping = config_.shaping_weight != 0.0;
  const double phi_before = shaping ? potential_of(p) : 0.0;
  const sim::RobotCommand cmd = command(action, kick_speed_for(p));
  const double dt = agent_model_.timing.dt;
  // The free path of this plan's keeper and ball (see OtherPath), built by the first clone.
  OtherPath* path = nullptr;
  const std::uint64_t first_step = p.world.step;
  if (other_follows_positions() && agent_model_.free_motion == sim::FreeMotion::closed_form) {
    path = &thread_other_path();
    const sim::RobotState& k0 = p.world.robots[kOther];
    if (path->task != id_ || path->steps == 0 || !same_bits(path->at[0].keeper, k0.pos) ||
        !same_bits(path->at[0].ball, p.world.ball.pos)) {
      path->task = id_;
      path->steps = std::min(config_.decision_steps, static_cast<int>(path->at.size()));
      sim::State free = p.world;
      for (int i = 0; i < path->steps; ++i) {
        sim::RobotState& k = free.robots[kOther];
        const sim::RobotCommand c = predicted_other(free, -1.0);
        path->at[static_cast<std::size_t>(i)] = {k.pos, free.ball.pos, c};
        // As sim::step moves them in a free control step.
        sim::move_free_robot_closed_form(agent_model_.robot, dt, k, c);
        if (sim::norm_sq(free.ball.vel) > 0.0) free.ball = sim::ball_free_flight(agent_model_.ball, free.ball, dt);
      }
    }
  }
  auto others = [&](sim::Commands& commands, int since_kick_steps) {
    if (!has_keeper()) return;
    if (path && since_kick_steps < 0) {
      const std::uint64_t i = p.world.step - first_step;
      if (i < static_cast<std::uint64_t>(path->steps)) {
        const OtherPath::Step& at = path->at[static_cast<std::size_t>(i)];
        if (same_bits(at.keeper, p.world.robots[kOther].pos) && same_bits(at.ball, p.world.ball.pos)) {
          commands.robot[kOther] = at.command;
          return;
        }
      }
    }
    commands.robot[kOther] = predicted_other(p.world, since_kick_steps < 0 ? -1.0 : (since_kick_steps + 1) * dt);
  };
  double success = -1.0;  // the shot's probability, at the step the agent kicks
  // With a keeper: how near the predicted shot comes to the keeper's body (the keeper moving as
  // the agent assumes, in the play-out): the least distance of the ball's path, control step
  // by control step, from the keeper's centre, less a robot and a ball radius.
  double keeper_clearance = std::numeric_limits<double>::infinity();
  Vec2 last_ball{};
  const double body = agent_model_.robot.radius + agent_model_.ball.radius;
  auto after = [&](const sim::StepEvents& ev) {
    if (success < 0.0) {
      for (const sim::Event& e : ev) {
        if (e.type == sim::EventType::kick && e.robot == kAgent) {
          success = shot_probability(p.world) * contact_probability(e.offset);
          last_ball = p.world.ball.pos;
        }
      }
      return;
    }
    if (!has_keeper()) return;
    const Vec2 k = p.world.robots[kOther].pos;
    const Vec2 b = p.world.ball.pos;
    const Vec2 seg = b - last_ball;
    const double len2 = sim::dot(seg, seg);
    const double f = len2 > 0.0 ? std::clamp(sim::dot(k - last_ball, seg) / len2, 0.0, 1.0) : 0.0;
    keeper_clearance = std::min(keeper_clearance, sim::norm(last_ball + seg * f - k) - body);
    last_ball = b;
  };
  // The agent's command is held; the others' too unless the assumed keeper moves by the state.
  const bool held = !has_keeper() || config_.opponent_model == OpponentModel::still;
  int outcome = run_decision(agent_model_, p.world, p.goal_step, config_.decision_steps, [&](int) { return cmd; },
                             others, after, held);
  p.elapsed_steps += config_.decision_steps;
  if (outcome == kNone) update_target(p);
  if (outcome == kNone) outcome = judge_end_of_decision(p.world, p.elapsed_steps);
  p.outcome = outcome;
  t.outcome = outcome;
  t.terminal = outcome != kNone;
  t.reward = outcome == kNone ? config_.reward_step : outcome == kGoal ? config_.reward_goal : config_.reward_failure;
  // A predicted shot is worth its probability of success: a goal by a hair is not a sure goal,
  // and a near miss (or a near save) is not a sure failure. Too fast stays what it is.
  if (success >= 0.0 && (outcome == kGoal || outcome == kMissed || outcome == kSaved)) {
    if (has_keeper() && !is_pass()) {
      // ... and past the keeper: a ball predicted to pass it by a hair is not sure to, and one
      // predicted to be saved is worth its small chance (as if it met the keeper's centre).
      const double margin = outcome == kSaved ? -body : keeper_clearance;
      success *= margin_chance(margin, config_.shot_keeper_sigma);
    }
    t.reward = config_.reward_failure + success * (config_.reward_goal - config_.reward_failure);
  }
  if (shaping) {
    const double phi_after = t.terminal ? 0.0 : potential_of(p);
    t.reward += config_.shaping_gamma * phi_after - phi_before;
  }
  return t;
}

double ShootTask::contact_probability(double offset) const {
  return margin_chance(agent_model_.kicker.kickable_half_width - std::abs(offset), config_.shot_contact_sigma);
}

double ShootTask::shot_probability(const sim::State& w) const {
  const ShootTaskConfig& c = config_;
  const sim::Model& m = agent_model_;
  const sim::BallState& b = w.ball;
  const double speed = sim::norm(b.vel);
  if (speed < 1e-9) return 0.0;
  const Vec2 dir = b.vel / speed;
  const sim::RobotState& me = w.robots[kAgent];
  const double sigma_angle = std::sqrt(c.shot_angle_sigma * c.shot_angle_sigma +
                                       std::pow(me.omega * c.shot_timing_sigma, 2) +
                                       std::pow(c.shot_velocity_sigma / speed, 2));
  auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double reach = sim::ball_stopping_distance(m.ball, b);
  if (is_pass()) {
    // The ball's path against the receiver's centre: received within receive_radius.
    const Vec2 r = w.robots[kOther].pos;
    const double along = sim::dot(r - b.pos, dir);
    if (along <= 0.0 || along > reach + c.receive_radius) return 0.0;
    const double offset = sim::cross(dir, r - b.pos);
    const double sd = std::max(1e-9, along * sigma_angle);
    return phi((c.receive_radius - offset) / sd) - phi((-c.receive_radius - offset) / sd);
  }
  const double goal_x = 0.5 * m.field.length;
  if (dir.x <= 1e-9) return 0.0;
  const double dist = (goal_x - b.pos.x) / dir.x;
  if (dist > reach) return 0.0;  // it stops before the goal line
  const double y = b.pos.y + dir.y * dist;
  const double half = 0.5 * m.field.goal_width - m.ball.radius;  // a ball nearer a post hits it
  const double in_goal = sigma_angle <= 0.0 ? (std::abs(y) < half ? 1.0 : 0.0) : [&] {
    const double sd = std::max(1e-9, dist * sigma_angle / std::max(1e-6, dir.x));
    return phi((half - y) / sd) - phi((-half - y) / sd);
  }();
  return in_goal;
}

double ShootTask::potential_of(Plan& p) const {
  ShootPlan::PotentialMemo& m = p.potential_memo;
  const sim::RobotState& agent = p.world.robots[kAgent];
  if (m.known && same_bits(m.agent, agent.pos) && same_bits(m.heading, agent.heading) &&
      same_bits(m.ball, p.world.ball.pos) && same_bits(m.target, p.target)) {
    return m.value;
  }
  const Vec2 head = sim::unit_from_angle(agent.heading);
  m = {agent.pos, p.world.ball.pos, p.target, agent.heading, head, potential(p, head), true};
  return m.value;
}

double ShootTask::potential(const Plan& p) const {
  return potential(p, sim::unit_from_angle(p.world.robots[kAgent].heading));
}

double ShootTask::potential(const Plan& p, Vec2 head) const {
  if (config_.shaping_weight == 0.0) return 0.0;
  const sim::RobotState& agent = p.world.robots[kAgent];
  const Vec2 ball = p.world.ball.pos;
  const Vec2 line = p.target - ball;
  const double len = sim::norm(line);
  const Vec2 u = len > 1e-9 ? line / len : Vec2{1.0, 0.0};
  const double contact = agent_model_.robot.front_distance + agent_model_.ball.radius;
  const Vec2 staging = ball - u * (contact + config_.staging_distance);
  const double closeness = std::max(0.0, 1.0 - sim::norm(agent.pos - staging) / config_.d_max);
  // cos(heading - direction of u), as a dot product of unit vectors.
  const double facing = 0.5 * (1.0 + sim::dot(head, u));
  return config_.shaping_weight * closeness * facing;
}

void ShootTask::features(const Plan& p, std::span<double> out) const {
  const sim::Model& m = agent_model_;
  const sim::RobotState& agent = p.world.robots[kAgent];
  const Vec2 ball = p.world.ball.pos;
  // u: along the ball-target line; n: to its left.
  const Vec2 line = p.target - ball;
  const double line_len = sim::norm(line);
  const Vec2 u = line_len > 1e-9 ? line / line_len : Vec2{1.0, 0.0};
  const Vec2 n = sim::perp(u);
  const Vec2 to_ball = ball - agent.pos;
  const double d = sim::norm(to_ball);
  // The heading's unit vector: potential_of() may have worked it out for this very heading.
  const ShootPlan::PotentialMemo& memo = p.potential_memo;
  const Vec2 head = memo.known && same_bits(memo.heading, agent.heading) ? memo.head : sim::unit_from_angle(agent.heading);
  // alpha: agent heading vs the ball-target line; beta: agent-ball line vs ball-target line.
  // Their cos and sin are dot and cross products of unit vectors (no atan2).
  const Vec2 along = d > 1e-9 ? to_ball / d : u;
  const double v_max = m.robot.max_speed;
  out[0] = d / config_.d_max;
  out[1] = sim::dot(head, u);
  out[2] = sim::cross(u, head);
  out[3] = sim::dot(along, u);
  out[4] = sim::cross(u, along);
  out[5] = sim::dot(agent.vel, u) / v_max;
  out[6] = sim::dot(agent.vel, n) / v_max;
  out[7] = agent.omega / m.robot.max_angular_speed;
  // The agent's position in the ball-target frame (ball at the origin, +x toward the
  // target): the same information as D and beta, in the coordinates in which the strike
  // channel behind the ball is a straight band, which a small MLP fits more easily.
  const Vec2 rel = agent.pos - ball;
  out[8] = sim::dot(rel, u) / config_.d_max;
  out[9] = sim::dot(rel, n) / config_.d_max;
  // The ball in the agent's frame (forward, left): where the ball is relative to the
  // kicker, which decides between a kick and a push.
  out[10] = sim::dot(to_ball, head) / config_.d_max;
  out[11] = sim::dot(to_ball, sim::perp(head)) / config_.d_max;
  std::size_t i = kNumBaseFeatures;
  const double half_goal = 0.5 * m.field.goal_width;
  if (moving_ball()) {
    constexpr double kBallSpeedRef = 2.0;  // m/s, scale of the ball-velocity inputs
    out[i++] = sim::dot(p.world.ball.vel, u) / kBallSpeedRef;
    out[i++] = sim::dot(p.world.ball.vel, n) / kBallSpeedRef;
    if (config_.lead_target) out[i++] = sim::dot(p.target - p.base_target, n) / half_goal;
  }
  if (has_keeper()) {
    const sim::RobotState& keeper = p.world.robots[kOther];
    out[i++] = (keeper.pos.y - p.target.y) / half_goal;
    out[i++] = keeper.vel.y / v_max;
  }
  if (config_.time_input) {
    const double limit = static_cast<double>(config_.max_decisions) * config_.decision_steps;
    out[i++] = std::clamp(1.0 - static_cast<double>(p.elapsed_steps) / limit, 0.0, 1.0);
  }
}

// ---------------------------------------------------------------------------------------
// The hand-coded agent

HandcodedAgent::HandcodedAgent(const ShootTask& task, skills::ShootParams params, bool best_gap)
    : task_(&task), shooter_(params), params_(params), best_gap_(best_gap) {}

HandcodedAgent::HandcodedAgent(const ShootTask& task) : HandcodedAgent(task, task.config().handcoded) {}

void HandcodedAgent::reset() {
  shooter_.reset();
  have_aim_ = false;
}

sim::RobotCommand HandcodedAgent::operator()(const AgentView& v) {
  const ShootTask& task = *task_;
  const ShootTaskConfig& c = task.config();
  const sim::Model& m = task.agent_model();
  const perception::Belief& b = v.belief;
  const double goal_x = 0.5 * m.field.length;
  Vec2 aim{goal_x, c.target_y};
  double kick = params_.kick_speed;
  if (task.is_pass()) {
    const perception::RobotBelief* r = b.robot(ShootTask::kReceiverId.team, ShootTask::kReceiverId.id);
    if (r) aim = r->pos;
    if (c.pass_arrival_speed > 0.0 && b.ball.valid) {
      kick = skills::pass_kick_speed(m, std::max(0.0, sim::norm(aim - b.ball.pos) - c.receive_radius),
                                     c.pass_arrival_speed, m.kicker.max_kick_speed);
    }
  } else if (!best_gap_) {
    aim = task.plan(v).target;  // the task's target mode, as the learned agent aims
  } else if (task.has_keeper() && b.ball.valid) {
    // The widest gap, chosen afresh until the strike starts; kept while striking, so that
    // the shooter is not turned away from an aim it is about to hit.
    if (!have_aim_ || shooter_.phase() != skills::Shooter::kStrike) {
      const perception::RobotBelief* k = b.robot(ShootTask::kKeeperId.team, ShootTask::kKeeperId.id);
      aim = skills::best_gap_target(m, b.ball.pos, kick, k, c.aim);
      if (have_aim_ && k) {  // keep the aim unless the new one is clearly better
        const double cap = c.aim.enough_margin;
        const double kept = std::min(skills::keeper_margin(m, b.ball.pos, kick, aim_, *k, c.aim.reaction_time), cap);
        const double best = std::min(skills::keeper_margin(m, b.ball.pos, kick, aim, *k, c.aim.reaction_time), cap);
        if (best < kept + c.aim.switch_margin) aim = aim_;
      }
    } else {
      aim = aim_;
    }
  }
  aim_ = aim;
  have_aim_ = true;
  shooter_.set_kick_speed(kick);
  return shooter_.command(m, b, ShootTask::kAgentId, aim);
}

}  // namespace sslrl::tasks
