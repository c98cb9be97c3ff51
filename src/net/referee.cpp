#include "net/referee.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "net/codec.hpp"

namespace sslrl::net {

namespace {

constexpr std::array<std::pair<RefereeCommand, std::string_view>, 18> kNames{{
    {RefereeCommand::halt, "HALT"},
    {RefereeCommand::stop, "STOP"},
    {RefereeCommand::normal_start, "NORMAL_START"},
    {RefereeCommand::force_start, "FORCE_START"},
    {RefereeCommand::prepare_kickoff_yellow, "PREPARE_KICKOFF_YELLOW"},
    {RefereeCommand::prepare_kickoff_blue, "PREPARE_KICKOFF_BLUE"},
    {RefereeCommand::prepare_penalty_yellow, "PREPARE_PENALTY_YELLOW"},
    {RefereeCommand::prepare_penalty_blue, "PREPARE_PENALTY_BLUE"},
    {RefereeCommand::direct_free_yellow, "DIRECT_FREE_YELLOW"},
    {RefereeCommand::direct_free_blue, "DIRECT_FREE_BLUE"},
    {RefereeCommand::indirect_free_yellow, "INDIRECT_FREE_YELLOW"},
    {RefereeCommand::indirect_free_blue, "INDIRECT_FREE_BLUE"},
    {RefereeCommand::timeout_yellow, "TIMEOUT_YELLOW"},
    {RefereeCommand::timeout_blue, "TIMEOUT_BLUE"},
    {RefereeCommand::goal_yellow, "GOAL_YELLOW"},
    {RefereeCommand::goal_blue, "GOAL_BLUE"},
    {RefereeCommand::ball_placement_yellow, "BALL_PLACEMENT_YELLOW"},
    {RefereeCommand::ball_placement_blue, "BALL_PLACEMENT_BLUE"},
}};

// The team a set-piece command is for (yellow and blue commands alternate, yellow first).
std::optional<sim::Team> team_of(RefereeCommand c) {
  const int v = static_cast<int>(c);
  if (v < static_cast<int>(RefereeCommand::prepare_kickoff_yellow)) return std::nullopt;
  return v % 2 == 0 ? sim::Team::yellow : sim::Team::blue;
}

bool ours(RefereeCommand c, sim::Team team) { return team_of(c) == team; }

}  // namespace

std::optional<RefereeCommand> parse_referee_command(std::string_view name) {
  for (const auto& [c, n] : kNames) {
    if (n == name) return c;
  }
  return std::nullopt;
}

std::string_view referee_command_name(RefereeCommand c) {
  for (const auto& [k, n] : kNames) {
    if (k == c) return n;
  }
  return "UNKNOWN_COMMAND";
}

std::string referee_command_names() {
  std::string s;
  for (const auto& [c, n] : kNames) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

RefereeRule rule_for(RefereeCommand c, sim::Team team) {
  switch (c) {
    case RefereeCommand::halt: return RefereeRule::halt;
    case RefereeCommand::normal_start:
    case RefereeCommand::force_start: return RefereeRule::play;
    case RefereeCommand::direct_free_yellow:
    case RefereeCommand::direct_free_blue:
    case RefereeCommand::indirect_free_yellow:
    case RefereeCommand::indirect_free_blue: return ours(c, team) ? RefereeRule::play : RefereeRule::stop;
    // Stoppages, the preparation of set pieces (ours too: sslrl's skills do not take kick-offs
    // or penalties from the prepared position), timeouts and ball placement (sslrl does not
    // place the ball): the STOP rules are always allowed.
    default: return RefereeRule::stop;
  }
}

bool waits_for_ball(RefereeCommand c, std::optional<RefereeCommand> previous, sim::Team team) {
  switch (c) {
    case RefereeCommand::normal_start:
      return previous && (*previous == RefereeCommand::prepare_kickoff_yellow || *previous == RefereeCommand::prepare_kickoff_blue ||
                          *previous == RefereeCommand::prepare_penalty_yellow || *previous == RefereeCommand::prepare_penalty_blue) &&
             !ours(*previous, team);
    case RefereeCommand::direct_free_yellow:
    case RefereeCommand::direct_free_blue:
    case RefereeCommand::indirect_free_yellow:
    case RefereeCommand::indirect_free_blue: return !ours(c, team);
    default: return false;
  }
}

sim::RobotCommand constrain(const sim::RobotCommand& c, RefereeRule rule, sim::Vec2 robot, double heading, sim::Vec2 ball,
                            const RefereeLimits& limits) {
  if (rule == RefereeRule::play) return c;
  sim::RobotCommand out;  // field frame, kicker off
  if (rule == RefereeRule::halt) return out;
  sim::Vec2 v = c.frame == sim::VelocityFrame::field ? c.velocity : sim::rotate(c.velocity, heading);
  const sim::Vec2 away = robot - ball;
  const double d = sim::norm(away);
  if (d < limits.ball_distance) {
    // Too close: leave along the ball-robot line (any direction if on top of the ball).
    const sim::Vec2 dir = d > 1e-9 ? away * (1.0 / d) : sim::unit_from_angle(heading + std::numbers::pi);
    v = dir * limits.stop_speed;
  } else if (d < limits.ball_distance + 0.3) {
    // Near the limit: no component toward the ball.
    const sim::Vec2 dir = away * (1.0 / d);
    const double toward = -sim::dot(v, dir);
    if (toward > 0.0) v = v + dir * toward;
  }
  const double speed = sim::norm(v);
  if (speed > limits.stop_speed) v = v * (limits.stop_speed / speed);
  out.velocity = v;
  out.omega = c.omega;
  return out;
}

bool RefereeState::update(const Referee& r) {
  if (last_) {
    const bool newer = r.command_counter > last_->command_counter ||
                       (r.command_counter == last_->command_counter && r.packet_timestamp_us >= last_->packet_timestamp_us) ||
                       // A restarted game controller counts from 0 again.
                       r.command_counter + 1000 < last_->command_counter;
    if (!newer) return false;
  }
  const std::optional<RefereeCommand> before = command();
  const bool changed = !last_ || last_->command_counter != r.command_counter || last_->command != r.command;
  if (changed && before) previous_ = before;
  last_ = r;
  return changed;
}

std::optional<RefereeCommand> RefereeState::command() const {
  return last_ ? std::optional<RefereeCommand>(last_->command) : std::nullopt;
}

int RefereeState::attack_sign(sim::Team team, int fallback) const {
  if (!last_ || !last_->blue_team_on_positive_half) return fallback;
  // Blue's goal on +x: blue attacks -x, yellow +x.
  const bool blue_attacks_positive = !*last_->blue_team_on_positive_half;
  const bool positive = team == sim::Team::blue ? blue_attacks_positive : !blue_attacks_positive;
  return positive ? +1 : -1;
}

namespace {
UdpSocket open_referee(Endpoint address, std::uint32_t iface) {
  return address.is_multicast() ? UdpSocket::multicast_receiver(address, iface) : UdpSocket::bind(address, true);
}
}  // namespace

RefereeListener::RefereeListener(Endpoint address, std::uint32_t iface)
    : socket_(open_referee(address, iface)), buffer_(kMaxMessageBytes + 1) {}

bool RefereeListener::poll(RefereeState& state) {
  bool changed = false;
  while (auto d = socket_.receive(buffer_)) {
    ++received_;
    const auto r = d->truncated() ? std::nullopt : decode_referee(Bytes(buffer_.data(), d->size));
    if (!r) {
      ++malformed_;
      continue;
    }
    changed |= state.update(*r);
  }
  return changed;
}

RefereeGate::RefereeGate(const RefereeConfig& config, sim::Team team) : config_(config), team_(team) {
  if (config_.address) {
    listener_.emplace(*config_.address, config_.interface);
    listen_until_ = steady_now() + config_.first_message_wait;
  }
}

std::string RefereeGate::on_change(bool command_changed, bool was_mirrored) {
  std::string line;
  if (command_changed) {
    const RefereeCommand c = *state_.command();
    ball_in_play_ = !waits_for_ball(c, state_.previous_command(), team_);
    ball_at_command_.reset();
    line = fmt::format("referee: {}", referee_command_name(c));
  }
  if (mirrored() != was_mirrored) {
    if (!line.empty()) line += "; ";
    line += fmt::format("attacking {}x", mirrored() ? "-" : "+");
  }
  return line;
}

std::string RefereeGate::poll() {
  if (!listener_) return {};
  const bool was = mirrored();
  return on_change(listener_->poll(state_), was);
}

std::string RefereeGate::take(const Referee& r) {
  const bool was = mirrored();
  return on_change(state_.update(r), was);
}

RefereeRule RefereeGate::rule() const {
  const auto c = state_.command();
  // Listening, nothing heard yet: stand still a moment rather than move under a HALT not yet
  // received; no game controller at all: nothing to obey.
  if (!c) return listener_ && steady_now() < listen_until_ ? RefereeRule::halt : RefereeRule::play;
  if (waits_for_ball(*c, state_.previous_command(), team_)) return ball_in_play_ ? RefereeRule::play : RefereeRule::stop;
  return rule_for(*c, team_);
}

sim::RobotCommand RefereeGate::constrain(const sim::RobotCommand& c, sim::Vec2 robot, double heading, sim::Vec2 ball) {
  if (!ball_in_play_) {
    if (!ball_at_command_) ball_at_command_ = ball;
    if (sim::norm(ball - *ball_at_command_) > config_.limits.ball_moved) ball_in_play_ = true;
  }
  return net::constrain(c, rule(), robot, heading, ball, config_.limits);
}

void mirror(DetectionFrame& f) {
  for (DetectedBall& b : f.balls) b.pos = b.pos * -1.0;
  for (DetectedRobot& r : f.robots) {
    r.pos = r.pos * -1.0;
    r.orientation = sim::wrap_angle(r.orientation + std::numbers::pi);
  }
}

void mirror(SimulatorControl& c) {
  auto neg = [](std::optional<double>& v) {
    if (v) *v = -*v;
  };
  if (c.ball) {
    neg(c.ball->x);
    neg(c.ball->y);
    neg(c.ball->vx);
    neg(c.ball->vy);
  }
  for (TeleportRobot& t : c.robots) {
    neg(t.x);
    neg(t.y);
    if (t.orientation) t.orientation = sim::wrap_angle(*t.orientation + std::numbers::pi);
    t.vx = -t.vx;
    t.vy = -t.vy;
  }
}

}  // namespace sslrl::net
