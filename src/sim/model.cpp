#include "sim/model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

namespace sslrl::sim {

std::string_view to_string(FieldPreset preset) {
  switch (preset) {
    case FieldPreset::thesis: return "thesis";
    case FieldPreset::div_b: return "div_b";
    case FieldPreset::div_a: return "div_a";
  }
  return "?";
}

std::optional<FieldPreset> parse_field_preset(std::string_view name) {
  if (name == "thesis") return FieldPreset::thesis;
  if (name == "div_b") return FieldPreset::div_b;
  if (name == "div_a") return FieldPreset::div_a;
  return std::nullopt;
}

std::string_view to_string(FreeMotion motion) {
  switch (motion) {
    case FreeMotion::substeps: return "substeps";
    case FreeMotion::closed_form: return "closed_form";
  }
  return "?";
}

std::optional<FreeMotion> parse_free_motion(std::string_view name) {
  if (name == "substeps") return FreeMotion::substeps;
  if (name == "closed_form") return FreeMotion::closed_form;
  return std::nullopt;
}

FieldParams field_preset(FieldPreset preset) {
  FieldParams f;
  switch (preset) {
    case FieldPreset::thesis:
      // The 2010-2013 SSL field the thesis used (seed ch. 1: 6.05 m x 4.05 m, with walls).
      // Goal 0.7 m and the 0.25 m boundary are the rules of that era; the defense area (two
      // quarter circles of 0.8 m joined by 0.35 m) is kept as its bounding box: our choice.
      f.length = 6.05;
      f.width = 4.05;
      f.boundary_width = 0.25;
      f.goal_boundary_width = 0.25;
      f.goal_width = 0.7;
      f.defense_area_depth = 0.8;
      f.defense_area_width = 1.95;
      f.penalty_mark_distance = 0.75;
      break;
    case FieldPreset::div_b:
      break;  // the defaults are the current Division B field
    case FieldPreset::div_a:
      f.length = 12.0;
      f.width = 9.0;
      f.boundary_width = 0.3;
      f.goal_boundary_width = 0.6;
      f.goal_width = 1.8;
      f.defense_area_depth = 1.8;
      f.defense_area_width = 3.6;
      f.penalty_mark_distance = 8.0;
      break;
  }
  return f;
}

namespace {

void add_segment(Model& m, Vec2 a, Vec2 b, double half_thickness) {
  m.segments[m.num_segments++] = Segment{a, b, half_thickness, true};
}

// A goal on the line x = side * length / 2: two side walls whose rounded front ends are the
// posts, and a back wall. Each is a capsule whose surface matches the rule geometry: the
// inner faces are goal_width apart, the inner depth is goal_depth.
void add_goal(Model& m, double side) {
  const FieldParams& f = m.field;
  const double t = f.goal_wall_thickness;
  const double g = 0.5 * f.goal_width;
  const double x0 = side * 0.5 * f.length;
  const double x_front = x0 + side * 0.5 * t;  // the post's rounded end touches the goal line
  const double x_back = x0 + side * (f.goal_depth + 0.5 * t);
  const double y_wall = g + 0.5 * t;
  add_segment(m, {x_front, y_wall}, {x_back, y_wall}, 0.5 * t);
  add_segment(m, {x_front, -y_wall}, {x_back, -y_wall}, 0.5 * t);
  add_segment(m, {x_back, -y_wall}, {x_back, y_wall}, 0.5 * t);
}

}  // namespace

Model make_model(const ModelParams& params) {
  Model m;
  static_cast<ModelParams&>(m) = params;
  m.sub_dt = m.timing.dt / m.timing.substeps;
  const double R = m.robot.radius;
  const double d = m.robot.front_distance;
  m.front_half_width = std::sqrt(std::max(0.0, R * R - d * d));
  const double far = d + m.ball.radius + m.kicker.kickable_depth;
  const double side = m.kicker.kickable_half_width;
  m.ball_touch_reach = std::max(R + m.ball.radius, std::sqrt(far * far + side * side));
  m.wall_max = {0.5 * m.field.length + m.field.goal_boundary_width,
                0.5 * m.field.width + m.field.boundary_width};
  m.wall_min = -m.wall_max;
  m.num_segments = 0;
  add_goal(m, +1.0);
  add_goal(m, -1.0);
  return m;
}

Model make_model(FieldPreset preset) {
  ModelParams p;
  p.field = field_preset(preset);
  return make_model(p);
}

namespace {

// Checks lo <= v <= hi (and that v is a number); fills `err` with the first failure.
bool check(std::string& err, const char* name, double v, double lo, double hi, const char* unit) {
  if (!err.empty()) return false;
  if (!std::isfinite(v) || v < lo || v > hi) {
    err = fmt::format("{} = {} is out of range [{}, {}] {}", name, v, lo, hi, unit);
    return false;
  }
  return true;
}

}  // namespace

std::string validate(const ModelParams& p) {
  std::string e;
  const FieldParams& f = p.field;
  check(e, "field.length", f.length, 1.0, 30.0, "m");
  check(e, "field.width", f.width, 1.0, 30.0, "m");
  check(e, "field.boundary_width", f.boundary_width, 0.05, 2.0, "m");
  check(e, "field.goal_width", f.goal_width, 0.1, f.width - 0.1, "m");
  check(e, "field.goal_depth", f.goal_depth, 0.05, 1.0, "m");
  check(e, "field.goal_wall_thickness", f.goal_wall_thickness, 0.001, 0.2, "m");
  check(e, "field.goal_boundary_width", f.goal_boundary_width,
        f.goal_depth + f.goal_wall_thickness + 0.01, 3.0, "m (must hold the goal)");
  check(e, "field.defense_area_depth", f.defense_area_depth, 0.0, 0.5 * f.length, "m");
  check(e, "field.defense_area_width", f.defense_area_width, 0.0, f.width, "m");
  check(e, "field.center_circle_radius", f.center_circle_radius, 0.0, 0.5 * f.width, "m");
  check(e, "field.penalty_mark_distance", f.penalty_mark_distance, 0.0, f.length, "m");
  check(e, "field.line_thickness", f.line_thickness, 0.0, 0.1, "m");
  const BallParams& b = p.ball;
  check(e, "ball.radius", b.radius, 0.005, 0.2, "m");
  check(e, "ball.sliding_deceleration", b.sliding_deceleration, 0.0, 100.0, "m/s^2");
  check(e, "ball.rolling_deceleration", b.rolling_deceleration, 0.0, 100.0, "m/s^2");
  check(e, "ball.slide_to_roll_ratio", b.slide_to_roll_ratio, 0.0, 1.0, "");
  check(e, "ball.wall_restitution", b.wall_restitution, 0.0, 1.0, "");
  check(e, "ball.robot_restitution", b.robot_restitution, 0.0, 1.0, "");
  check(e, "ball.robot_tangential_damping", b.robot_tangential_damping, 0.0, 1.0, "");
  const RobotParams& r = p.robot;
  check(e, "robot.radius", r.radius, 0.02, 0.5, "m");
  check(e, "robot.front_distance", r.front_distance, 0.0, r.radius, "m (at most robot.radius)");
  check(e, "robot.max_speed", r.max_speed, 0.0, 20.0, "m/s");
  check(e, "robot.max_acceleration", r.max_acceleration, 0.0, 100.0, "m/s^2");
  check(e, "robot.max_angular_speed", r.max_angular_speed, 0.0, 100.0, "rad/s");
  check(e, "robot.max_angular_acceleration", r.max_angular_acceleration, 0.0, 1000.0, "rad/s^2");
  check(e, "robot.robot_restitution", r.robot_restitution, 0.0, 1.0, "");
  check(e, "robot.height", r.height, 0.01, 1.0, "m");
  const KickerParams& k = p.kicker;
  check(e, "kicker.kickable_depth", k.kickable_depth, 0.0, 0.2, "m");
  check(e, "kicker.kickable_half_width", k.kickable_half_width, 0.0, r.radius, "m");
  check(e, "kicker.max_kick_speed", k.max_kick_speed, 0.0, 6.5, "m/s (rule limit 6.5)");
  check(e, "kicker.default_kick_speed", k.default_kick_speed, 0.0, k.max_kick_speed, "m/s");
  check(e, "kicker.recharge_time", k.recharge_time, 0.0, 10.0, "s");
  check(e, "kicker.tangential_share", k.tangential_share, 0.0, 1.0, "");
  check(e, "kicker.normal_share", k.normal_share, 0.0, 1.0, "");
  check(e, "kicker.speed_scale", k.speed_scale, 0.5, 1.5, "");
  check(e, "kicker.speed_noise", k.speed_noise, 0.0, 2.0, "m/s");
  check(e, "kicker.weak_kick_rate", k.weak_kick_rate, 0.0, 1.0, "");
  check(e, "kicker.weak_kick_factor", k.weak_kick_factor, 0.0, 1.0, "");
  const VisionParams& v = p.vision;
  check(e, "vision.position_noise", v.position_noise, 0.0, 1.0, "m");
  check(e, "vision.angle_noise", v.angle_noise, 0.0, 1.0, "rad");
  check(e, "vision.latency", v.latency, 0.0, kMaxLatency, "s");
  if (v.cameras != 1 && v.cameras != 2 && v.cameras != 4) {
    if (e.empty()) e = fmt::format("vision.cameras = {} must be 1, 2 or 4", v.cameras);
  }
  check(e, "vision.camera_overlap", v.camera_overlap, 0.0, 5.0, "m");
  check(e, "vision.camera_height", v.camera_height, 0.5, 20.0, "m");
  check(e, "vision.ball_miss_rate", v.ball_miss_rate, 0.0, 1.0, "");
  check(e, "vision.robot_miss_rate", v.robot_miss_rate, 0.0, 1.0, "");
  check(e, "vision.occlusion", v.occlusion, 0, 1, "(0 or 1)");
  check(e, "vision.camera_offset", v.camera_offset, 0.0, 0.5, "m");
  const TimingParams& t = p.timing;
  check(e, "timing.dt", t.dt, 1e-4, 0.1, "s");
  check(e, "timing.substeps", t.substeps, 1, 64, "");
  check(e, "timing.max_steps", t.max_steps, 0, 1e9, "control steps (0: no timeout)");
  return e;
}

}  // namespace sslrl::sim
