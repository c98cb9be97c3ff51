#include "skills/shoot.hpp"

#include <algorithm>
#include <cmath>

namespace sslrl::skills {

using sim::Vec2;

sim::RobotCommand shoot(const sim::Model& model, const sim::Observation& obs, int self,
                        Vec2 target, const ShootParams& p, ShootDebug* debug) {
  const sim::RobotObservation& me = obs.robots[self];
  // Where the ball will be by the time we reach it (first order; zero for a still ball).
  const double reach_time = sim::norm(obs.ball_pos - me.pos) / std::max(0.5, p.motion.max_speed);
  const Vec2 ball = obs.ball_pos + obs.ball_vel * (p.lead_time_gain * reach_time);
  Vec2 line = target - ball;
  const double line_len = sim::norm(line);
  const Vec2 u = line_len > 1e-9 ? line / line_len : Vec2{1.0, 0.0};
  const Vec2 n = sim::perp(u);
  const double aim = std::atan2(u.y, u.x);

  const double contact = model.robot.front_distance + model.ball.radius;  // centre to ball centre
  const Vec2 rel = me.pos - ball;
  const double along = sim::dot(rel, u);    // negative: behind the ball
  const double lateral = sim::dot(rel, n);  // signed offset from the line
  const double heading_error = std::abs(sim::wrap_angle(aim - me.heading));

  int phase;
  sim::RobotCommand cmd;
  const bool behind = along < -(contact - 0.01);
  if (!behind || (std::abs(lateral) > p.around_clearance && along > -contact - 0.3)) {
    // Go around: pass the ball on the side we are on, at a safe distance.
    phase = 0;
    const double side = lateral >= 0.0 ? 1.0 : -1.0;
    const Vec2 waypoint = ball + n * (side * p.around_clearance) - u * (contact + p.staging_distance);
    cmd = go_to_point(model, me, waypoint, aim, p.motion);
    if (!behind && std::abs(lateral) < p.around_clearance) {
      // Too close in front or beside the ball: step sideways first, away from it.
      const Vec2 away = n * side;
      cmd.velocity = away * std::min(p.motion.max_speed, model.robot.max_speed);
    }
  } else if (std::abs(lateral) <= p.lateral_tolerance && heading_error <= p.heading_tolerance) {
    phase = 2;
    cmd.frame = sim::VelocityFrame::field;
    cmd.velocity = u * p.strike_speed - n * (p.lateral_gain * lateral);
    cmd.omega = turn_toward(model, me.heading, aim, p.motion.heading_gain);
    cmd.kick = sim::KickMode::auto_kick;
    cmd.kick_speed = p.kick_speed;
  } else {
    phase = 1;
    const Vec2 staging = ball - u * (contact + p.staging_distance);
    cmd = go_to_point(model, me, staging, aim, p.motion);
    // Already on the line and facing the target: let the kicker fire if the ball comes in.
    if (heading_error <= p.heading_tolerance) {
      cmd.kick = sim::KickMode::auto_kick;
      cmd.kick_speed = p.kick_speed;
    }
  }
  if (debug) debug->phase = phase;
  return cmd;
}

}  // namespace sslrl::skills
