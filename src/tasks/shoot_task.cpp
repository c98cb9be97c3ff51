#include "tasks/shoot_task.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "sim/observe.hpp"
#include "sim/step.hpp"

namespace sslrl::tasks {

using sim::Vec2;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
}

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
    case TargetMode::receiver: return "receiver";
  }
  return "?";
}

std::optional<TargetMode> parse_target_mode(std::string_view name) {
  for (TargetMode m : {TargetMode::center, TargetMode::open_segment, TargetMode::far_corner, TargetMode::receiver}) {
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
  const int delay_frames = static_cast<int>(std::lround(keeper_delay_ms * 1e-3 / model.timing.dt));
  if (keeper_delay_ms < 0 || delay_frames > sim::kMaxDelayFrames ||
      std::abs(delay_frames * model.timing.dt * 1e3 - keeper_delay_ms) > 0.5) {
    return fmt::format("keeper_delay_ms = {} must be a whole number of control steps ({:.3g} ms), at most {}",
                       keeper_delay_ms, model.timing.dt * 1e3, sim::kMaxDelayFrames);
  }
  if (!(keeper.line_offset >= 0.0 && keeper.line_offset <= 1.0)) return bad("keeper.line_offset", keeper.line_offset, "[0, 1] m");
  if (!(keeper.max_acceleration >= 0.0 && keeper.max_acceleration <= model.robot.max_acceleration)) {
    return bad("keeper.max_acceleration", keeper.max_acceleration, fmt::format("[0, {}] m/s^2 (robot.max_acceleration)", model.robot.max_acceleration));
  }
  if (!(keeper.react_speed >= 0.0 && keeper.react_speed <= 6.5)) return bad("keeper.react_speed", keeper.react_speed, "[0, 6.5] m/s");
  if (!(keeper.motion.max_speed > 0.0 && keeper.motion.max_speed <= model.robot.max_speed)) {
    return bad("keeper.max_speed", keeper.motion.max_speed, fmt::format("(0, {}] m/s (robot.max_speed)", model.robot.max_speed));
  }
  const bool pass = target_mode == TargetMode::receiver;
  if (pass && keeper.kind != skills::KeeperKind::none) return "a pass (target mode receiver) has no goalkeeper";
  if ((target_mode == TargetMode::open_segment || target_mode == TargetMode::far_corner) &&
      keeper.kind == skills::KeeperKind::none) {
    return fmt::format("target mode {} needs a goalkeeper", to_string(target_mode));
  }
  if (target_mode == TargetMode::open_segment && keeper.kind != skills::KeeperKind::static_spot) {
    return "target mode open_segment needs the static goalkeeper (the gap must not move)";
  }
  if (!(receive_radius > model.robot.radius && receive_radius <= 1.0)) {
    return bad("receive_radius", receive_radius, fmt::format("({}, 1] m (beyond the robot's body)", model.robot.radius));
  }
  if (!(receive_max_speed > 0.0 && receive_max_speed <= 6.5)) return bad("receive_max_speed", receive_max_speed, "(0, 6.5] m/s");
  if (!(std::abs(target_y) <= 0.5 * model.field.goal_width)) {
    return bad("target_y", target_y, fmt::format("[-{0}, {0}] m (inside the goal)", 0.5 * model.field.goal_width));
  }
  return sim::validate(model);
}

ShootTask::ShootTask(ShootTaskConfig config) : config_(std::move(config)) {
  if (const std::string e = config_.validate(); !e.empty()) throw std::invalid_argument(e);
  model_ = sim::make_model(config_.model);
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
  handcoded_.kick_speed = config_.kick_speed;
}

ShootState ShootTask::reset(std::uint64_t seed) const {
  ShootState s;
  s.world = sim::make_state(seed);
  sim::Rng& rng = s.world.rng;
  const ShootTaskConfig& c = config_;
  const Vec2 ball{rng.uniform(c.ball_x.lo, c.ball_x.hi), rng.uniform(c.ball_y.lo, c.ball_y.hi)};
  const double margin = model_.robot.radius + 0.02;
  const Vec2 lo = model_.wall_min + Vec2{margin, margin};
  const Vec2 hi = model_.wall_max - Vec2{margin, margin};
  const double goal_x = 0.5 * model_.field.length;
  // The other robot first: the target depends on it.
  Vec2 other;
  double other_heading = 0.0;
  if (has_keeper()) {
    const double max_y = skills::keeper_max_y(model_);
    s.keeper_spot_y = std::clamp(rng.uniform(c.keeper_spot_y.lo, c.keeper_spot_y.hi), -max_y, max_y);
    const double y = c.keeper.kind == skills::KeeperKind::static_spot ? s.keeper_spot_y
                                                                      : skills::dynamic_keeper_y(model_, c.keeper, ball);
    other = {skills::keeper_line_x(model_, c.keeper), y};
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
  s.world.ball.pos = ball;
  sim::add_robot(s.world, sim::Team::blue, 0, {}, 0.0);  // the agent, placed below
  if (has_keeper()) {
    const int k = sim::add_robot(s.world, sim::Team::yellow, 0, other, other_heading);
    s.world.robots[k].observation_delay =
        static_cast<std::uint8_t>(std::lround(c.keeper_delay_ms * 1e-3 / model_.timing.dt));
  } else if (is_pass()) {
    sim::add_robot(s.world, sim::Team::blue, 1, other, other_heading);
  }
  update_target(s);  // without ball motion yet: the line the agent is placed on
  const Vec2 u = (s.target - ball) / sim::norm(s.target - ball);
  Vec2 agent;
  // Draw until the agent stands inside the walls, clear of the goal; bearing 0 is straight
  // behind the ball on the ball-target line.
  for (int attempt = 0;; ++attempt) {
    const double dist = rng.uniform(c.agent_distance.lo, c.agent_distance.hi);
    const double bearing = rng.uniform(c.agent_bearing_deg.lo, c.agent_bearing_deg.hi) * kDegToRad;
    agent = ball - sim::rotate(u, bearing) * dist;
    const bool inside = agent.x > lo.x && agent.x < hi.x && agent.y > lo.y && agent.y < hi.y &&
                        agent.x < 0.5 * model_.field.length - margin;
    if (inside || attempt > 1000) break;
  }
  const double heading = rng.uniform(c.agent_heading_deg.lo, c.agent_heading_deg.hi) * kDegToRad;
  s.world.robots[kAgent].pos = agent;
  s.world.robots[kAgent].heading = sim::wrap_angle(heading);
  Vec2 ball_vel{};
  if (moving_ball()) {
    // The ball must stay in play if nobody touches it: its rolling path ends at least
    // kInPlayMargin inside the field lines (so not in the goal either). Directions are drawn
    // until one does; if none of 100 does, the last is kept at the highest speed that does.
    constexpr double kInPlayMargin = 0.3;  // m
    const Vec2 lo_play{-goal_x + kInPlayMargin, -0.5 * model_.field.width + kInPlayMargin};
    const Vec2 hi_play{goal_x - kInPlayMargin, 0.5 * model_.field.width - kInPlayMargin};
    auto stays_in_play = [&](Vec2 dir, double speed) {
      const sim::BallState b{ball, dir * speed, speed};
      const Vec2 stop = ball + dir * sim::ball_stopping_distance(model_.ball, b);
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
  sim::place_ball(model_, s.world, ball, ball_vel);
  update_target(s);
  return s;
}

void ShootTask::update_target(State& s) const {
  const ShootTaskConfig& c = config_;
  const double goal_x = 0.5 * model_.field.length;
  const double half_goal = 0.5 * model_.field.goal_width;
  Vec2 t{goal_x, c.target_y};
  switch (c.target_mode) {
    case TargetMode::center: break;
    case TargetMode::open_segment: {
      // Gaps between the posts and the keeper's body (seen where the keeper stands).
      const double ky = s.world.robots[kOther].pos.y;
      const double r = model_.robot.radius;
      const double low = (ky - r) - (-half_goal);
      const double high = half_goal - (ky + r);
      t.y = low > high ? 0.5 * (-half_goal + ky - r) : 0.5 * (ky + r + half_goal);
      break;
    }
    case TargetMode::far_corner: {
      const double ky = s.world.robots[kOther].pos.y;
      const double side = ky > 0.0 ? -1.0 : 1.0;
      t.y = side * (half_goal - c.corner_margin);
      break;
    }
    case TargetMode::receiver: t = s.world.robots[kOther].pos; break;
  }
  s.base_target = t;
  s.target = t;
  if (c.lead_target) {
    const Vec2 ball = s.world.ball.pos;
    const Vec2 line = t - ball;
    const double dist = sim::norm(line);
    if (dist > 1e-9) {
      const Vec2 n = sim::perp(line / dist);
      const double sideways = sim::dot(s.world.ball.vel, n);
      s.target = t - n * (sideways * dist / c.kick_speed);
    }
  }
}

void ShootTask::command_others(State& s, sim::Commands& commands) const {
  if (!has_keeper()) return;  // a receiver stands still (zero command)
  const sim::Observation obs = sim::observe(model_, s.world, kOther);
  commands.robot[kOther] = skills::goalkeeper(model_, obs, kOther, config_.keeper, s.keeper_spot_y);
}

sim::RobotCommand ShootTask::command(int action) const {
  const Action& a = actions_[static_cast<std::size_t>(action)];
  sim::RobotCommand cmd;
  cmd.frame = sim::VelocityFrame::robot;
  cmd.velocity = sim::unit_from_angle(a.direction) * a.speed;
  cmd.omega = a.omega;
  cmd.kick = sim::KickMode::auto_kick;
  cmd.kick_speed = config_.kick_speed;
  return cmd;
}

int ShootTask::play_out_shot(State& s, const FrameObserver* on_frame) const {
  const int max_steps = static_cast<int>(config_.shot_timeout / model_.timing.dt);
  bool keeper_touched = false;
  const int failed = [&] {
    for (int i = 0; i < max_steps; ++i) {
      sim::Commands commands;  // the agent stands still, kicker off
      command_others(s, commands);
      const Vec2 before = s.world.ball.pos;
      const double speed_before = sim::norm(s.world.ball.vel);
      const sim::StepEvents ev = sim::step(model_, s.world, commands);
      if (on_frame) (*on_frame)(s.world, ev);
      if (is_pass()) {
        // Received if the ball's path this step came within the radius of the receiver.
        const Vec2 r = s.world.robots[kOther].pos;
        const Vec2 seg = s.world.ball.pos - before;
        const double len2 = sim::dot(seg, seg);
        const double t = len2 > 0.0 ? std::clamp(sim::dot(r - before, seg) / len2, 0.0, 1.0) : 0.0;
        if (sim::norm(before + seg * t - r) <= config_.receive_radius) {
          if (speed_before > config_.receive_max_speed) return kTooFast;
          s.goal_step = static_cast<std::int32_t>(s.world.step);
          return kGoal;
        }
      }
      for (const sim::Event& e : ev) {
        if (e.type == sim::EventType::collision && e.collision == sim::CollisionKind::ball_robot &&
            e.robot == kOther && has_keeper()) {
          keeper_touched = true;
        }
      }
      if (const sim::Event* g = ev.find(sim::EventType::goal)) {
        if (g->side > 0 && !is_pass()) {
          s.goal_step = static_cast<std::int32_t>(s.world.step);
          return kGoal;
        }
        return kMissed;  // own goal, or a pass into the goal
      }
      if (ev.has(sim::EventType::ball_out)) return kMissed;
      if (sim::norm(s.world.ball.vel) < config_.stopped_speed) return kMissed;
    }
    return kMissed;
  }();
  return failed == kMissed && keeper_touched ? kSaved : failed;
}

template <class CommandFn>
rl::Transition ShootTask::advance(State& s, CommandFn&& command_at,
                                  const FrameObserver* on_frame) const {
  rl::Transition t;
  if (s.outcome != kNone) {  // stepping a finished episode changes nothing
    t.terminal = true;
    t.outcome = s.outcome;
    return t;
  }
  const double phi_before = potential(s);
  int outcome = kNone;
  for (int k = 0; k < config_.decision_steps && outcome == kNone; ++k) {
    sim::Commands commands;
    commands.robot[kAgent] = command_at(s);
    command_others(s, commands);
    const sim::StepEvents ev = sim::step(model_, s.world, commands);
    if (on_frame) (*on_frame)(s.world, ev);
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
      outcome = play_out_shot(s, on_frame);
    } else if (pushed) {
      outcome = kPushed;
    } else if (ev.has(sim::EventType::goal) || ev.has(sim::EventType::ball_out)) {
      outcome = kBallLost;  // the ball left play without the agent's kick
    }
  }
  ++s.decisions;
  if (outcome == kNone) update_target(s);
  if (outcome == kNone) {
    if (sim::norm(s.world.ball.pos - s.world.robots[kAgent].pos) > config_.d_max) {
      outcome = kBallLost;
    } else if (s.decisions >= config_.max_decisions) {
      outcome = kTimeout;
    }
  }
  s.outcome = outcome;
  t.outcome = outcome;
  t.terminal = outcome != kNone;
  t.reward = outcome == kNone ? config_.reward_step
             : outcome == kGoal ? config_.reward_goal
                                : config_.reward_failure;
  if (config_.shaping_weight != 0.0) {
    const double phi_after = t.terminal ? 0.0 : potential(s);
    t.reward += config_.shaping_gamma * phi_after - phi_before;
  }
  return t;
}

rl::Transition ShootTask::step(State& s, int action) const {
  const sim::RobotCommand cmd = command(action);
  return advance(s, [&](const State&) { return cmd; }, nullptr);
}

rl::Transition ShootTask::step(State& s, int action, const FrameObserver& on_frame) const {
  const sim::RobotCommand cmd = command(action);
  return advance(s, [&](const State&) { return cmd; }, &on_frame);
}

namespace {
auto handcoded_command(const sim::Model& model, const skills::ShootParams& params) {
  return [&model, &params](ShootState& st) {
    const sim::Observation obs = sim::observe(model, st.world, ShootTask::kAgent);
    return skills::shoot(model, obs, ShootTask::kAgent, st.target, params);
  };
}
}  // namespace

rl::Transition ShootTask::step_handcoded(State& s, const skills::ShootParams& params) const {
  return advance(s, handcoded_command(model_, params), nullptr);
}

rl::Transition ShootTask::step_handcoded(State& s, const skills::ShootParams& params,
                                         const FrameObserver& on_frame) const {
  return advance(s, handcoded_command(model_, params), &on_frame);
}

double ShootTask::potential(const State& s) const {
  if (config_.shaping_weight == 0.0) return 0.0;
  const sim::RobotState& agent = s.world.robots[kAgent];
  const Vec2 ball = s.world.ball.pos;
  const Vec2 line = s.target - ball;
  const Vec2 u = line / sim::norm(line);
  const double contact = model_.robot.front_distance + model_.ball.radius;
  const Vec2 staging = ball - u * (contact + config_.staging_distance);
  const double closeness = std::max(0.0, 1.0 - sim::norm(agent.pos - staging) / config_.d_max);
  const double facing = 0.5 * (1.0 + std::cos(agent.heading - std::atan2(u.y, u.x)));
  return config_.shaping_weight * closeness * facing;
}

void ShootTask::features(const State& s, std::span<double> out) const {
  const sim::RobotState& agent = s.world.robots[kAgent];
  const Vec2 ball = s.world.ball.pos;
  const Vec2 line = s.target - ball;
  const double psi = std::atan2(line.y, line.x);  // direction of the ball-target line
  const Vec2 to_ball = ball - agent.pos;
  const double d = sim::norm(to_ball);
  // alpha: agent heading vs the ball-target line; beta: agent-ball line vs ball-target line.
  const double alpha = sim::wrap_angle(agent.heading - psi);
  const double beta = d > 1e-9 ? sim::wrap_angle(std::atan2(to_ball.y, to_ball.x) - psi) : 0.0;
  const Vec2 u = sim::unit_from_angle(psi);
  const Vec2 n = sim::perp(u);
  const double v_max = model_.robot.max_speed;
  out[0] = d / config_.d_max;
  out[1] = std::cos(alpha);
  out[2] = std::sin(alpha);
  out[3] = std::cos(beta);
  out[4] = std::sin(beta);
  out[5] = sim::dot(agent.vel, u) / v_max;
  out[6] = sim::dot(agent.vel, n) / v_max;
  out[7] = agent.omega / model_.robot.max_angular_speed;
  // The agent's position in the ball-target frame (ball at the origin, +x toward the
  // target): the same information as D and beta, in the coordinates in which the strike
  // channel behind the ball is a straight band, which a small MLP fits more easily.
  const Vec2 rel = agent.pos - ball;
  out[8] = sim::dot(rel, u) / config_.d_max;
  out[9] = sim::dot(rel, n) / config_.d_max;
  // The ball in the agent's frame (forward, left): where the ball is relative to the
  // kicker, which decides between a kick and a push.
  const Vec2 head = sim::unit_from_angle(agent.heading);
  out[10] = sim::dot(to_ball, head) / config_.d_max;
  out[11] = sim::dot(to_ball, sim::perp(head)) / config_.d_max;
  std::size_t i = kNumBaseFeatures;
  const double half_goal = 0.5 * model_.field.goal_width;
  if (moving_ball()) {
    constexpr double kBallSpeedRef = 2.0;  // m/s, scale of the ball-velocity inputs
    out[i++] = sim::dot(s.world.ball.vel, u) / kBallSpeedRef;
    out[i++] = sim::dot(s.world.ball.vel, n) / kBallSpeedRef;
    if (config_.lead_target) out[i++] = sim::dot(s.target - s.base_target, n) / half_goal;
  }
  if (has_keeper()) {
    const sim::RobotState& keeper = s.world.robots[kOther];
    out[i++] = (keeper.pos.y - s.target.y) / half_goal;
    out[i++] = keeper.vel.y / v_max;
  }
}

}  // namespace sslrl::tasks
