#include "net/convert.hpp"

#include <cmath>
#include <string>

namespace sslrl::net {

namespace {

constexpr double kMmPerM = 1000.0;

float mm(double metres) { return static_cast<float>(metres * kMmPerM); }
double metres(float millimetres) { return static_cast<double>(millimetres) / kMmPerM; }
// Geometry lengths are whole millimetres on the wire.
std::int32_t mm_int(double m) { return static_cast<std::int32_t>(std::lround(m * kMmPerM)); }
double metres_int(std::int32_t millimetres) { return static_cast<double>(millimetres) / kMmPerM; }

proto::Team to_proto(sim::Team t) { return t == sim::Team::blue ? proto::BLUE : proto::YELLOW; }
// A team that was not sent, UNKNOWN, or a number the enum lacks (protobuf keeps those as unknown
// fields, so has_team() is false) is no team: the caller refuses it.
std::optional<sim::Team> team_of(const proto::RobotId& id) {
  if (!id.has_team()) return std::nullopt;
  switch (id.team()) {
    case proto::BLUE: return sim::Team::blue;
    case proto::YELLOW: return sim::Team::yellow;
    default: return std::nullopt;
  }
}
void set_robot_id(proto::RobotId* p, std::optional<sim::Team> team, std::optional<int> id) {
  if (id) p->set_id(static_cast<std::uint32_t>(*id));
  if (team) p->set_team(to_proto(*team));
}
template <class T, class P>
std::optional<T> opt(bool has, P value) {
  return has ? std::optional<T>(static_cast<T>(value)) : std::nullopt;
}

void set_robot(proto::SSL_DetectionRobot* r, const DetectedRobot& d) {
  r->set_confidence(static_cast<float>(d.confidence));
  r->set_robot_id(static_cast<std::uint32_t>(d.id));
  r->set_x(mm(d.pos.x));
  r->set_y(mm(d.pos.y));
  r->set_orientation(static_cast<float>(d.orientation));
  // No camera image: pixel coordinates are required on the wire, we send the field position.
  r->set_pixel_x(mm(d.pos.x));
  r->set_pixel_y(mm(d.pos.y));
  if (d.height > 0.0) r->set_height(mm(d.height));
}

DetectedRobot get_robot(const proto::SSL_DetectionRobot& r, sim::Team team) {
  DetectedRobot d;
  d.team = team;
  d.id = static_cast<int>(r.robot_id());
  d.pos = {metres(r.x()), metres(r.y())};
  d.orientation = static_cast<double>(r.orientation());
  d.confidence = static_cast<double>(r.confidence());
  d.height = r.has_height() ? metres(r.height()) : 0.0;
  return d;
}

void add_line(proto::SSL_GeometryFieldSize* f, const char* name, proto::SSL_FieldShapeType type,
              double x1, double y1, double x2, double y2, double thickness) {
  proto::SSL_FieldLineSegment* l = f->add_field_lines();
  l->set_name(name);
  l->mutable_p1()->set_x(mm(x1));
  l->mutable_p1()->set_y(mm(y1));
  l->mutable_p2()->set_x(mm(x2));
  l->mutable_p2()->set_y(mm(y2));
  l->set_thickness(mm(thickness));
  l->set_type(type);
}


}  // namespace

proto::SSL_DetectionFrame to_proto(const DetectionFrame& f) {
  proto::SSL_DetectionFrame p;
  p.set_frame_number(f.frame_number);
  p.set_t_capture(f.t_capture);
  p.set_t_sent(f.t_sent);
  p.set_camera_id(f.camera_id);
  if (f.t_capture_camera) p.set_t_capture_camera(*f.t_capture_camera);
  for (const DetectedBall& b : f.balls) {
    proto::SSL_DetectionBall* pb = p.add_balls();
    pb->set_confidence(static_cast<float>(b.confidence));
    pb->set_x(mm(b.pos.x));
    pb->set_y(mm(b.pos.y));
    pb->set_z(mm(b.z));
    pb->set_pixel_x(mm(b.pos.x));
    pb->set_pixel_y(mm(b.pos.y));
  }
  for (const DetectedRobot& r : f.robots) {
    set_robot(r.team == sim::Team::blue ? p.add_robots_blue() : p.add_robots_yellow(), r);
  }
  return p;
}

DetectionFrame from_proto(const proto::SSL_DetectionFrame& p) {
  DetectionFrame f;
  f.frame_number = p.frame_number();
  f.t_capture = p.t_capture();
  f.t_sent = p.t_sent();
  f.camera_id = p.camera_id();
  if (p.has_t_capture_camera()) f.t_capture_camera = p.t_capture_camera();
  for (const proto::SSL_DetectionBall& b : p.balls()) {
    f.balls.push_back({{metres(b.x()), metres(b.y())}, metres(b.z()), static_cast<double>(b.confidence())});
  }
  for (const proto::SSL_DetectionRobot& r : p.robots_blue()) f.robots.push_back(get_robot(r, sim::Team::blue));
  for (const proto::SSL_DetectionRobot& r : p.robots_yellow()) f.robots.push_back(get_robot(r, sim::Team::yellow));
  return f;
}

proto::SSL_GeometryData to_proto(const FieldGeometry& g) {
  proto::SSL_GeometryData p;
  proto::SSL_GeometryFieldSize* f = p.mutable_field();
  f->set_field_length(mm_int(g.field_length));
  f->set_field_width(mm_int(g.field_width));
  f->set_goal_width(mm_int(g.goal_width));
  f->set_goal_depth(mm_int(g.goal_depth));
  f->set_boundary_width(mm_int(g.boundary_width));
  f->set_boundary_width_goal_line(mm_int(g.boundary_width_goal_line));
  f->set_penalty_area_depth(mm_int(g.penalty_area_depth));
  f->set_penalty_area_width(mm_int(g.penalty_area_width));
  f->set_center_circle_radius(mm_int(g.center_circle_radius));
  f->set_line_thickness(mm_int(g.line_thickness));
  f->set_goal_center_to_penalty_mark(mm_int(g.goal_center_to_penalty_mark));
  f->set_goal_height(mm_int(g.goal_height));
  f->set_ball_radius(mm(g.ball_radius));
  f->set_max_robot_radius(mm(g.max_robot_radius));
  // Markings, as grSim and the ER-Force simulator send them (names are free text on the wire;
  // the shape types identify them).
  const double hl = 0.5 * g.field_length;
  const double hw = 0.5 * g.field_width;
  const double t = g.line_thickness;
  const double pd = g.penalty_area_depth;
  const double ph = 0.5 * g.penalty_area_width;
  add_line(f, "TopTouchLine", proto::TopTouchLine, -hl, hw, hl, hw, t);
  add_line(f, "BottomTouchLine", proto::BottomTouchLine, -hl, -hw, hl, -hw, t);
  add_line(f, "LeftGoalLine", proto::LeftGoalLine, -hl, -hw, -hl, hw, t);
  add_line(f, "RightGoalLine", proto::RightGoalLine, hl, -hw, hl, hw, t);
  add_line(f, "HalfwayLine", proto::HalfwayLine, 0, -hw, 0, hw, t);
  add_line(f, "CenterLine", proto::CenterLine, -hl, 0, hl, 0, t);
  add_line(f, "LeftPenaltyStretch", proto::LeftPenaltyStretch, -hl + pd, -ph, -hl + pd, ph, t);
  add_line(f, "RightPenaltyStretch", proto::RightPenaltyStretch, hl - pd, -ph, hl - pd, ph, t);
  add_line(f, "LeftFieldLeftPenaltyStretch", proto::LeftFieldLeftPenaltyStretch, -hl, -ph, -hl + pd, -ph, t);
  add_line(f, "LeftFieldRightPenaltyStretch", proto::LeftFieldRightPenaltyStretch, -hl, ph, -hl + pd, ph, t);
  add_line(f, "RightFieldLeftPenaltyStretch", proto::RightFieldLeftPenaltyStretch, hl, ph, hl - pd, ph, t);
  add_line(f, "RightFieldRightPenaltyStretch", proto::RightFieldRightPenaltyStretch, hl, -ph, hl - pd, -ph, t);
  proto::SSL_FieldCircularArc* arc = f->add_field_arcs();
  arc->set_name("CenterCircle");
  arc->mutable_center()->set_x(0);
  arc->mutable_center()->set_y(0);
  arc->set_radius(mm(g.center_circle_radius));
  arc->set_a1(0.0f);
  arc->set_a2(static_cast<float>(2.0 * 3.14159265358979323846));
  arc->set_thickness(mm(t));
  arc->set_type(proto::CenterCircle);
  if (g.ball_model) {
    proto::SSL_BallModelStraightTwoPhase* m = p.mutable_models()->mutable_straight_two_phase();
    m->set_acc_slide(g.ball_model->acc_slide);
    m->set_acc_roll(g.ball_model->acc_roll);
    m->set_k_switch(g.ball_model->k_switch);
  }
  return p;
}

FieldGeometry from_proto(const proto::SSL_GeometryData& p) {
  const proto::SSL_GeometryFieldSize& f = p.field();
  FieldGeometry g;
  g.field_length = metres_int(f.field_length());
  g.field_width = metres_int(f.field_width());
  g.goal_width = metres_int(f.goal_width());
  g.goal_depth = metres_int(f.goal_depth());
  g.boundary_width = metres_int(f.boundary_width());
  g.boundary_width_goal_line = f.has_boundary_width_goal_line() ? metres_int(f.boundary_width_goal_line()) : g.boundary_width;
  g.penalty_area_depth = metres_int(f.penalty_area_depth());
  g.penalty_area_width = metres_int(f.penalty_area_width());
  g.center_circle_radius = metres_int(f.center_circle_radius());
  g.line_thickness = metres_int(f.line_thickness());
  g.goal_center_to_penalty_mark = metres_int(f.goal_center_to_penalty_mark());
  g.goal_height = metres_int(f.goal_height());
  g.ball_radius = metres(f.ball_radius());
  g.max_robot_radius = metres(f.max_robot_radius());
  g.num_lines = f.field_lines_size();
  g.num_arcs = f.field_arcs_size();
  if (p.has_models() && p.models().has_straight_two_phase()) {
    const auto& m = p.models().straight_two_phase();
    g.ball_model = TwoPhaseBallModel{m.acc_slide(), m.acc_roll(), m.k_switch()};
  }
  return g;
}

proto::SSL_WrapperPacket to_proto(const VisionPacket& v) {
  proto::SSL_WrapperPacket p;
  if (v.detection) *p.mutable_detection() = to_proto(*v.detection);
  if (v.geometry) *p.mutable_geometry() = to_proto(*v.geometry);
  if (v.source) p.set_source(static_cast<proto::SSL_Source>(static_cast<int>(*v.source)));
  return p;
}

VisionPacket from_proto(const proto::SSL_WrapperPacket& p) {
  VisionPacket v;
  if (p.has_detection()) v.detection = from_proto(p.detection());
  if (p.has_geometry()) v.geometry = from_proto(p.geometry());
  if (p.has_source()) v.source = static_cast<VisionSource>(static_cast<int>(p.source()));
  return v;
}

proto::RobotControl to_proto(const RobotControl& c) {
  proto::RobotControl p;
  for (const WireRobotCommand& w : c.commands) {
    proto::RobotCommand* r = p.add_robot_commands();
    r->set_id(static_cast<std::uint32_t>(w.id));
    switch (w.move) {
      case MoveKind::none: break;
      case MoveKind::wheel: {
        proto::MoveWheelVelocity* m = r->mutable_move_command()->mutable_wheel_velocity();
        m->set_front_right(static_cast<float>(w.wheels[0]));
        m->set_back_right(static_cast<float>(w.wheels[1]));
        m->set_back_left(static_cast<float>(w.wheels[2]));
        m->set_front_left(static_cast<float>(w.wheels[3]));
        break;
      }
      case MoveKind::local: {
        proto::MoveLocalVelocity* m = r->mutable_move_command()->mutable_local_velocity();
        m->set_forward(static_cast<float>(w.velocity.x));
        m->set_left(static_cast<float>(w.velocity.y));
        m->set_angular(static_cast<float>(w.angular));
        break;
      }
      case MoveKind::global: {
        proto::MoveGlobalVelocity* m = r->mutable_move_command()->mutable_global_velocity();
        m->set_x(static_cast<float>(w.velocity.x));
        m->set_y(static_cast<float>(w.velocity.y));
        m->set_angular(static_cast<float>(w.angular));
        break;
      }
    }
    if (w.kick_speed) r->set_kick_speed(static_cast<float>(*w.kick_speed));
    if (w.kick_angle) r->set_kick_angle(static_cast<float>(*w.kick_angle));
    if (w.dribbler_speed) r->set_dribbler_speed(static_cast<float>(*w.dribbler_speed));
  }
  return p;
}

RobotControl from_proto(const proto::RobotControl& p) {
  RobotControl c;
  for (const proto::RobotCommand& r : p.robot_commands()) {
    WireRobotCommand w;
    w.id = static_cast<int>(r.id());
    if (r.has_move_command()) {
      const proto::RobotMoveCommand& m = r.move_command();
      if (m.has_wheel_velocity()) {
        w.move = MoveKind::wheel;
        const auto& v = m.wheel_velocity();
        w.wheels = {v.front_right(), v.back_right(), v.back_left(), v.front_left()};
      } else if (m.has_local_velocity()) {
        w.move = MoveKind::local;
        const auto& v = m.local_velocity();
        w.velocity = {v.forward(), v.left()};
        w.angular = v.angular();
      } else if (m.has_global_velocity()) {
        w.move = MoveKind::global;
        const auto& v = m.global_velocity();
        w.velocity = {v.x(), v.y()};
        w.angular = v.angular();
      }
    }
    if (r.has_kick_speed()) w.kick_speed = r.kick_speed();
    if (r.has_kick_angle()) w.kick_angle = r.kick_angle();
    if (r.has_dribbler_speed()) w.dribbler_speed = r.dribbler_speed();
    c.commands.push_back(w);
  }
  return c;
}

proto::SimulatorError to_proto(const SimulatorError& e) {
  proto::SimulatorError p;
  if (!e.code.empty()) p.set_code(e.code);
  if (!e.message.empty()) p.set_message(e.message);
  return p;
}

SimulatorError from_proto(const proto::SimulatorError& p) { return {p.code(), p.message()}; }

proto::RobotControlResponse to_proto(const RobotControlResponse& r) {
  proto::RobotControlResponse p;
  for (const SimulatorError& e : r.errors) *p.add_errors() = to_proto(e);
  for (const RobotFeedback& f : r.feedback) {
    proto::RobotFeedback* pf = p.add_feedback();
    pf->set_id(static_cast<std::uint32_t>(f.id));
    if (f.dribbler_ball_contact) pf->set_dribbler_ball_contact(*f.dribbler_ball_contact);
  }
  return p;
}

RobotControlResponse from_proto(const proto::RobotControlResponse& p) {
  RobotControlResponse r;
  for (const auto& e : p.errors()) r.errors.push_back(from_proto(e));
  for (const auto& f : p.feedback()) {
    r.feedback.push_back({static_cast<int>(f.id()), opt<bool>(f.has_dribbler_ball_contact(), f.dribbler_ball_contact())});
  }
  return r;
}

proto::SimulatorControl to_proto(const SimulatorControl& c) {
  proto::SimulatorControl p;
  if (c.ball) {
    proto::TeleportBall* b = p.mutable_teleport_ball();
    const TeleportBall& t = *c.ball;
    if (t.x) b->set_x(static_cast<float>(*t.x));
    if (t.y) b->set_y(static_cast<float>(*t.y));
    if (t.z) b->set_z(static_cast<float>(*t.z));
    if (t.vx) b->set_vx(static_cast<float>(*t.vx));
    if (t.vy) b->set_vy(static_cast<float>(*t.vy));
    if (t.vz) b->set_vz(static_cast<float>(*t.vz));
    if (t.teleport_safely) b->set_teleport_safely(true);
    if (t.roll) b->set_roll(true);
    if (t.by_force) b->set_by_force(true);
  }
  for (const TeleportRobot& t : c.robots) {
    proto::TeleportRobot* r = p.add_teleport_robot();
    set_robot_id(r->mutable_id(), t.team, t.id);
    if (t.x) r->set_x(static_cast<float>(*t.x));
    if (t.y) r->set_y(static_cast<float>(*t.y));
    if (t.orientation) r->set_orientation(static_cast<float>(*t.orientation));
    if (t.vx != 0.0) r->set_v_x(static_cast<float>(t.vx));
    if (t.vy != 0.0) r->set_v_y(static_cast<float>(t.vy));
    if (t.v_angular != 0.0) r->set_v_angular(static_cast<float>(t.v_angular));
    if (t.present) r->set_present(*t.present);
    if (t.by_force) r->set_by_force(true);
  }
  if (c.simulation_speed) p.set_simulation_speed(static_cast<float>(*c.simulation_speed));
  return p;
}

SimulatorControl from_proto(const proto::SimulatorControl& p) {
  SimulatorControl c;
  if (p.has_teleport_ball()) {
    const proto::TeleportBall& b = p.teleport_ball();
    TeleportBall t;
    if (b.has_x()) t.x = b.x();
    if (b.has_y()) t.y = b.y();
    if (b.has_z()) t.z = b.z();
    if (b.has_vx()) t.vx = b.vx();
    if (b.has_vy()) t.vy = b.vy();
    if (b.has_vz()) t.vz = b.vz();
    t.teleport_safely = b.teleport_safely();
    t.roll = b.roll();
    t.by_force = b.by_force();
    c.ball = t;
  }
  for (const proto::TeleportRobot& r : p.teleport_robot()) {
    TeleportRobot t;
    t.team = team_of(r.id());
    t.id = static_cast<int>(r.id().id());
    if (r.has_x()) t.x = r.x();
    if (r.has_y()) t.y = r.y();
    if (r.has_orientation()) t.orientation = r.orientation();
    t.vx = r.v_x();
    t.vy = r.v_y();
    t.v_angular = r.v_angular();
    if (r.has_present()) t.present = r.present();
    t.by_force = r.by_force();
    c.robots.push_back(t);
  }
  if (p.has_simulation_speed()) c.simulation_speed = p.simulation_speed();
  return c;
}

namespace {

void any_to_proto(const AnyMessage& a, google::protobuf::Any* p) {
  p->set_type_url(a.type_url);
  p->set_value(a.value);
}
AnyMessage any_from_proto(const google::protobuf::Any& p) { return {p.type_url(), p.value()}; }

proto::RobotSpecs specs_to_proto(const RobotSpecs& s) {
  proto::RobotSpecs p;
  set_robot_id(p.mutable_id(), s.team, s.id);
  if (s.radius) p.set_radius(static_cast<float>(*s.radius));
  if (s.height) p.set_height(static_cast<float>(*s.height));
  if (s.mass) p.set_mass(static_cast<float>(*s.mass));
  if (s.max_linear_kick_speed) p.set_max_linear_kick_speed(static_cast<float>(*s.max_linear_kick_speed));
  if (s.max_chip_kick_speed) p.set_max_chip_kick_speed(static_cast<float>(*s.max_chip_kick_speed));
  if (s.center_to_dribbler) p.set_center_to_dribbler(static_cast<float>(*s.center_to_dribbler));
  if (s.limits) {
    proto::RobotLimits* l = p.mutable_limits();
    const RobotLimits& r = *s.limits;
    if (r.acc_speedup_absolute_max) l->set_acc_speedup_absolute_max(static_cast<float>(*r.acc_speedup_absolute_max));
    if (r.acc_speedup_angular_max) l->set_acc_speedup_angular_max(static_cast<float>(*r.acc_speedup_angular_max));
    if (r.acc_brake_absolute_max) l->set_acc_brake_absolute_max(static_cast<float>(*r.acc_brake_absolute_max));
    if (r.acc_brake_angular_max) l->set_acc_brake_angular_max(static_cast<float>(*r.acc_brake_angular_max));
    if (r.vel_absolute_max) l->set_vel_absolute_max(static_cast<float>(*r.vel_absolute_max));
    if (r.vel_angular_max) l->set_vel_angular_max(static_cast<float>(*r.vel_angular_max));
  }
  if (s.wheel_angles) {
    proto::RobotWheelAngles* w = p.mutable_wheel_angles();
    w->set_front_right(static_cast<float>((*s.wheel_angles)[0]));
    w->set_back_right(static_cast<float>((*s.wheel_angles)[1]));
    w->set_back_left(static_cast<float>((*s.wheel_angles)[2]));
    w->set_front_left(static_cast<float>((*s.wheel_angles)[3]));
  }
  for (const AnyMessage& a : s.custom) any_to_proto(a, p.add_custom());
  return p;
}

RobotSpecs specs_from_proto(const proto::RobotSpecs& p) {
  RobotSpecs s;
  s.team = team_of(p.id());
  s.id = opt<int>(p.id().has_id(), p.id().id());
  s.radius = opt<double>(p.has_radius(), p.radius());
  s.height = opt<double>(p.has_height(), p.height());
  s.mass = opt<double>(p.has_mass(), p.mass());
  s.max_linear_kick_speed = opt<double>(p.has_max_linear_kick_speed(), p.max_linear_kick_speed());
  s.max_chip_kick_speed = opt<double>(p.has_max_chip_kick_speed(), p.max_chip_kick_speed());
  s.center_to_dribbler = opt<double>(p.has_center_to_dribbler(), p.center_to_dribbler());
  if (p.has_limits()) {
    const proto::RobotLimits& l = p.limits();
    s.limits = RobotLimits{opt<double>(l.has_acc_speedup_absolute_max(), l.acc_speedup_absolute_max()),
                           opt<double>(l.has_acc_speedup_angular_max(), l.acc_speedup_angular_max()),
                           opt<double>(l.has_acc_brake_absolute_max(), l.acc_brake_absolute_max()),
                           opt<double>(l.has_acc_brake_angular_max(), l.acc_brake_angular_max()),
                           opt<double>(l.has_vel_absolute_max(), l.vel_absolute_max()),
                           opt<double>(l.has_vel_angular_max(), l.vel_angular_max())};
  }
  if (p.has_wheel_angles()) {
    const proto::RobotWheelAngles& w = p.wheel_angles();
    s.wheel_angles = std::array<double, 4>{w.front_right(), w.back_right(), w.back_left(), w.front_left()};
  }
  for (const auto& a : p.custom()) s.custom.push_back(any_from_proto(a));
  return s;
}

}  // namespace

proto::SimulatorCommand to_proto(const SimulatorCommand& c) {
  proto::SimulatorCommand p;
  if (c.control) *p.mutable_control() = to_proto(*c.control);
  if (c.config) {
    proto::SimulatorConfig* cfg = p.mutable_config();
    if (c.config->geometry) *cfg->mutable_geometry() = to_proto(*c.config->geometry);
    for (const RobotSpecs& s : c.config->robot_specs) *cfg->add_robot_specs() = specs_to_proto(s);
    if (c.config->realism) {
      proto::RealismConfig* r = cfg->mutable_realism_config();
      for (const AnyMessage& a : c.config->realism->custom) any_to_proto(a, r->add_custom());
    }
    if (c.config->vision_port) cfg->set_vision_port(*c.config->vision_port);
  }
  return p;
}

SimulatorCommand from_proto(const proto::SimulatorCommand& p) {
  SimulatorCommand c;
  if (p.has_control()) c.control = from_proto(p.control());
  if (p.has_config()) {
    SimulatorConfig cfg;
    const proto::SimulatorConfig& pc = p.config();
    if (pc.has_geometry()) cfg.geometry = from_proto(pc.geometry());
    for (const proto::RobotSpecs& s : pc.robot_specs()) cfg.robot_specs.push_back(specs_from_proto(s));
    if (pc.has_realism_config()) {
      RealismConfig r;
      for (const auto& a : pc.realism_config().custom()) r.custom.push_back(any_from_proto(a));
      cfg.realism = r;
    }
    if (pc.has_vision_port()) cfg.vision_port = pc.vision_port();
    c.config = cfg;
  }
  return c;
}

proto::RobotSpecErForce to_proto(const RobotSpecErForce& s) {
  proto::RobotSpecErForce p;
  if (s.shoot_radius) p.set_shoot_radius(static_cast<float>(*s.shoot_radius));
  if (s.dribbler_width) p.set_dribbler_width(static_cast<float>(*s.dribbler_width));
  return p;
}

RobotSpecErForce from_proto(const proto::RobotSpecErForce& p) {
  return {opt<double>(p.has_shoot_radius(), p.shoot_radius()), opt<double>(p.has_dribbler_width(), p.dribbler_width())};
}

proto::RealismConfigErForce to_proto(const RealismConfigErForce& c) {
  proto::RealismConfigErForce p;
  auto f = [](const std::optional<double>& v, auto set) {
    if (v) set(static_cast<float>(*v));
  };
  f(c.stddev_ball_p, [&](float v) { p.set_stddev_ball_p(v); });
  f(c.stddev_robot_p, [&](float v) { p.set_stddev_robot_p(v); });
  f(c.stddev_robot_phi, [&](float v) { p.set_stddev_robot_phi(v); });
  f(c.stddev_ball_area, [&](float v) { p.set_stddev_ball_area(v); });
  if (c.enable_invisible_ball) p.set_enable_invisible_ball(*c.enable_invisible_ball);
  f(c.ball_visibility_threshold, [&](float v) { p.set_ball_visibility_threshold(v); });
  f(c.camera_overlap, [&](float v) { p.set_camera_overlap(v); });
  f(c.dribbler_ball_detections, [&](float v) { p.set_dribbler_ball_detections(v); });
  f(c.camera_position_error, [&](float v) { p.set_camera_position_error(v); });
  f(c.robot_command_loss, [&](float v) { p.set_robot_command_loss(v); });
  f(c.robot_response_loss, [&](float v) { p.set_robot_response_loss(v); });
  f(c.missing_ball_detections, [&](float v) { p.set_missing_ball_detections(v); });
  if (c.vision_delay) p.set_vision_delay(*c.vision_delay);
  if (c.vision_processing_time) p.set_vision_processing_time(*c.vision_processing_time);
  if (c.simulate_dribbling) p.set_simulate_dribbling(*c.simulate_dribbling);
  f(c.object_position_offset, [&](float v) { p.set_object_position_offset(v); });
  f(c.missing_robot_detections, [&](float v) { p.set_missing_robot_detections(v); });
  if (c.command_delay) p.set_command_delay(*c.command_delay);
  return p;
}

RealismConfigErForce from_proto(const proto::RealismConfigErForce& p) {
  RealismConfigErForce c;
  c.stddev_ball_p = opt<double>(p.has_stddev_ball_p(), p.stddev_ball_p());
  c.stddev_robot_p = opt<double>(p.has_stddev_robot_p(), p.stddev_robot_p());
  c.stddev_robot_phi = opt<double>(p.has_stddev_robot_phi(), p.stddev_robot_phi());
  c.stddev_ball_area = opt<double>(p.has_stddev_ball_area(), p.stddev_ball_area());
  c.enable_invisible_ball = opt<bool>(p.has_enable_invisible_ball(), p.enable_invisible_ball());
  c.ball_visibility_threshold = opt<double>(p.has_ball_visibility_threshold(), p.ball_visibility_threshold());
  c.camera_overlap = opt<double>(p.has_camera_overlap(), p.camera_overlap());
  c.dribbler_ball_detections = opt<double>(p.has_dribbler_ball_detections(), p.dribbler_ball_detections());
  c.camera_position_error = opt<double>(p.has_camera_position_error(), p.camera_position_error());
  c.robot_command_loss = opt<double>(p.has_robot_command_loss(), p.robot_command_loss());
  c.robot_response_loss = opt<double>(p.has_robot_response_loss(), p.robot_response_loss());
  c.missing_ball_detections = opt<double>(p.has_missing_ball_detections(), p.missing_ball_detections());
  c.vision_delay = opt<std::int64_t>(p.has_vision_delay(), p.vision_delay());
  c.vision_processing_time = opt<std::int64_t>(p.has_vision_processing_time(), p.vision_processing_time());
  c.simulate_dribbling = opt<bool>(p.has_simulate_dribbling(), p.simulate_dribbling());
  c.object_position_offset = opt<double>(p.has_object_position_offset(), p.object_position_offset());
  c.missing_robot_detections = opt<double>(p.has_missing_robot_detections(), p.missing_robot_detections());
  c.command_delay = opt<std::uint64_t>(p.has_command_delay(), p.command_delay());
  return c;
}

proto::SimulatorResponse to_proto(const SimulatorResponse& r) {
  proto::SimulatorResponse p;
  for (const SimulatorError& e : r.errors) *p.add_errors() = to_proto(e);
  return p;
}

SimulatorResponse from_proto(const proto::SimulatorResponse& p) {
  SimulatorResponse r;
  for (const auto& e : p.errors()) r.errors.push_back(from_proto(e));
  return r;
}

proto::grSim_Packet to_proto(const GrsimPacket& g) {
  proto::grSim_Packet p;
  if (g.commands) {
    proto::grSim_Commands* c = p.mutable_commands();
    c->set_timestamp(g.commands->timestamp);
    c->set_isteamyellow(g.commands->yellow);
    for (const GrsimRobotCommand& r : g.commands->robots) {
      proto::grSim_Robot_Command* pr = c->add_robot_commands();
      pr->set_id(static_cast<std::uint32_t>(r.id));
      pr->set_kickspeedx(static_cast<float>(r.kick_speed_x));
      pr->set_kickspeedz(static_cast<float>(r.kick_speed_z));
      pr->set_veltangent(static_cast<float>(r.vel_tangent));
      pr->set_velnormal(static_cast<float>(r.vel_normal));
      pr->set_velangular(static_cast<float>(r.vel_angular));
      pr->set_spinner(r.spinner);
      pr->set_wheelsspeed(r.wheels_speed);
      if (r.wheels_speed) {
        pr->set_wheel1(static_cast<float>(r.wheels[0]));
        pr->set_wheel2(static_cast<float>(r.wheels[1]));
        pr->set_wheel3(static_cast<float>(r.wheels[2]));
        pr->set_wheel4(static_cast<float>(r.wheels[3]));
      }
    }
  }
  if (g.replacement) {
    proto::grSim_Replacement* rep = p.mutable_replacement();
    if (g.replacement->ball) {
      proto::grSim_BallReplacement* b = rep->mutable_ball();
      const GrsimBallReplacement& gb = *g.replacement->ball;
      if (gb.x) b->set_x(*gb.x);
      if (gb.y) b->set_y(*gb.y);
      if (gb.vx) b->set_vx(*gb.vx);
      if (gb.vy) b->set_vy(*gb.vy);
    }
    for (const GrsimRobotReplacement& r : g.replacement->robots) {
      proto::grSim_RobotReplacement* pr = rep->add_robots();
      pr->set_x(r.x);
      pr->set_y(r.y);
      pr->set_dir(r.dir);
      pr->set_id(static_cast<std::uint32_t>(r.id));
      pr->set_yellowteam(r.yellow);
      if (r.turn_on) pr->set_turnon(*r.turn_on);
    }
  }
  return p;
}

GrsimPacket from_proto(const proto::grSim_Packet& p) {
  GrsimPacket g;
  if (p.has_commands()) {
    GrsimCommands c;
    c.timestamp = p.commands().timestamp();
    c.yellow = p.commands().isteamyellow();
    for (const proto::grSim_Robot_Command& r : p.commands().robot_commands()) {
      GrsimRobotCommand gr;
      gr.id = static_cast<int>(r.id());
      gr.kick_speed_x = r.kickspeedx();
      gr.kick_speed_z = r.kickspeedz();
      gr.vel_tangent = r.veltangent();
      gr.vel_normal = r.velnormal();
      gr.vel_angular = r.velangular();
      gr.spinner = r.spinner();
      gr.wheels_speed = r.wheelsspeed();
      if (gr.wheels_speed) gr.wheels = {r.wheel1(), r.wheel2(), r.wheel3(), r.wheel4()};
      c.robots.push_back(gr);
    }
    g.commands = c;
  }
  if (p.has_replacement()) {
    GrsimReplacement rep;
    if (p.replacement().has_ball()) {
      const proto::grSim_BallReplacement& b = p.replacement().ball();
      GrsimBallReplacement gb;
      if (b.has_x()) gb.x = b.x();
      if (b.has_y()) gb.y = b.y();
      if (b.has_vx()) gb.vx = b.vx();
      if (b.has_vy()) gb.vy = b.vy();
      rep.ball = gb;
    }
    for (const proto::grSim_RobotReplacement& r : p.replacement().robots()) {
      GrsimRobotReplacement gr{r.x(), r.y(), r.dir(), static_cast<int>(r.id()), r.yellowteam(), std::nullopt};
      if (r.has_turnon()) gr.turn_on = r.turnon();
      rep.robots.push_back(gr);
    }
    g.replacement = rep;
  }
  return g;
}

namespace {

void set_team(proto::Referee::TeamInfo* p, const RefereeTeam& t) {
  p->set_name(t.name);
  p->set_score(static_cast<std::uint32_t>(t.score));
  p->set_red_cards(static_cast<std::uint32_t>(t.red_cards));
  for (std::uint32_t y : t.yellow_card_times_us) p->add_yellow_card_times(y);
  p->set_yellow_cards(static_cast<std::uint32_t>(t.yellow_cards));
  p->set_timeouts(static_cast<std::uint32_t>(t.timeouts));
  p->set_timeout_time(static_cast<std::uint32_t>(t.timeout_time_us));
  p->set_goalkeeper(static_cast<std::uint32_t>(t.goalkeeper));
  if (t.foul_counter) p->set_foul_counter(static_cast<std::uint32_t>(*t.foul_counter));
  if (t.ball_placement_failures) p->set_ball_placement_failures(static_cast<std::uint32_t>(*t.ball_placement_failures));
  if (t.can_place_ball) p->set_can_place_ball(*t.can_place_ball);
  if (t.max_allowed_bots) p->set_max_allowed_bots(static_cast<std::uint32_t>(*t.max_allowed_bots));
  if (t.bot_substitution_intent) p->set_bot_substitution_intent(*t.bot_substitution_intent);
  if (t.ball_placement_failures_reached) p->set_ball_placement_failures_reached(*t.ball_placement_failures_reached);
  if (t.bot_substitution_allowed) p->set_bot_substitution_allowed(*t.bot_substitution_allowed);
  if (t.bot_substitutions_left) p->set_bot_substitutions_left(static_cast<std::uint32_t>(*t.bot_substitutions_left));
  if (t.bot_substitution_time_left_us) p->set_bot_substitution_time_left(*t.bot_substitution_time_left_us);
  if (t.hull_color) p->set_hull_color(static_cast<proto::HullColor>(*t.hull_color));
}

RefereeTeam get_team(const proto::Referee::TeamInfo& p) {
  RefereeTeam t;
  t.name = p.name();
  t.score = static_cast<int>(p.score());
  t.red_cards = static_cast<int>(p.red_cards());
  t.yellow_card_times_us.assign(p.yellow_card_times().begin(), p.yellow_card_times().end());
  t.yellow_cards = static_cast<int>(p.yellow_cards());
  t.timeouts = static_cast<int>(p.timeouts());
  t.timeout_time_us = static_cast<std::int64_t>(p.timeout_time());
  t.goalkeeper = static_cast<int>(p.goalkeeper());
  t.foul_counter = opt<int>(p.has_foul_counter(), p.foul_counter());
  t.ball_placement_failures = opt<int>(p.has_ball_placement_failures(), p.ball_placement_failures());
  t.can_place_ball = opt<bool>(p.has_can_place_ball(), p.can_place_ball());
  t.max_allowed_bots = opt<int>(p.has_max_allowed_bots(), p.max_allowed_bots());
  t.bot_substitution_intent = opt<bool>(p.has_bot_substitution_intent(), p.bot_substitution_intent());
  t.ball_placement_failures_reached = opt<bool>(p.has_ball_placement_failures_reached(), p.ball_placement_failures_reached());
  t.bot_substitution_allowed = opt<bool>(p.has_bot_substitution_allowed(), p.bot_substitution_allowed());
  t.bot_substitutions_left = opt<int>(p.has_bot_substitutions_left(), p.bot_substitutions_left());
  t.bot_substitution_time_left_us = opt<std::uint32_t>(p.has_bot_substitution_time_left(), p.bot_substitution_time_left());
  t.hull_color = opt<int>(p.has_hull_color(), p.hull_color());
  return t;
}

// Game events pass through as bytes: ours were parsed (and so complete) on the way in, and the
// same bytes parse again on the way out.
void add_event(google::protobuf::RepeatedPtrField<proto::GameEvent>* out, const GameEventBytes& e) {
  proto::GameEvent* g = out->Add();
  g->ParsePartialFromString(e.bytes);
  if (e.type) g->set_type(static_cast<proto::GameEvent::Type>(*e.type));
}

GameEventBytes get_event(const proto::GameEvent& g) {
  GameEventBytes e;
  e.type = opt<int>(g.has_type(), g.type());
  g.SerializePartialToString(&e.bytes);
  return e;
}

proto::Referee::Command command_to_proto(RefereeCommand c) { return static_cast<proto::Referee::Command>(static_cast<int>(c)); }
RefereeCommand command_from_proto(proto::Referee::Command c) { return static_cast<RefereeCommand>(static_cast<int>(c)); }

}  // namespace

proto::Referee to_proto(const Referee& r) {
  proto::Referee p;
  if (r.source_identifier) p.set_source_identifier(*r.source_identifier);
  if (r.match_type) p.set_match_type(static_cast<proto::MatchType>(*r.match_type));
  p.set_packet_timestamp(r.packet_timestamp_us);
  p.set_stage(static_cast<proto::Referee::Stage>(r.stage));
  if (r.stage_time_left_us) p.set_stage_time_left(*r.stage_time_left_us);
  p.set_command(command_to_proto(r.command));
  p.set_command_counter(r.command_counter);
  p.set_command_timestamp(r.command_timestamp_us);
  set_team(p.mutable_yellow(), r.yellow);
  set_team(p.mutable_blue(), r.blue);
  if (r.designated_position) {
    p.mutable_designated_position()->set_x(mm(r.designated_position->x));
    p.mutable_designated_position()->set_y(mm(r.designated_position->y));
  }
  if (r.blue_team_on_positive_half) p.set_blue_team_on_positive_half(*r.blue_team_on_positive_half);
  if (r.next_command) p.set_next_command(command_to_proto(*r.next_command));
  for (const GameEventBytes& e : r.game_events) add_event(p.mutable_game_events(), e);
  for (const GameEventProposal& g : r.game_event_proposals) {
    proto::GameEventProposalGroup* pg = p.add_game_event_proposals();
    if (g.id) pg->set_id(*g.id);
    for (const GameEventBytes& e : g.game_events) add_event(pg->mutable_game_events(), e);
    if (g.accepted) pg->set_accepted(*g.accepted);
  }
  if (r.current_action_time_remaining_us) p.set_current_action_time_remaining(*r.current_action_time_remaining_us);
  if (r.status_message) p.set_status_message(*r.status_message);
  return p;
}

Referee from_proto(const proto::Referee& p) {
  Referee r;
  r.source_identifier = opt<std::string>(p.has_source_identifier(), p.source_identifier());
  r.match_type = opt<int>(p.has_match_type(), p.match_type());
  r.packet_timestamp_us = p.packet_timestamp();
  r.stage = static_cast<int>(p.stage());
  r.stage_time_left_us = opt<std::int64_t>(p.has_stage_time_left(), p.stage_time_left());
  r.command = command_from_proto(p.command());
  r.command_counter = p.command_counter();
  r.command_timestamp_us = p.command_timestamp();
  r.yellow = get_team(p.yellow());
  r.blue = get_team(p.blue());
  if (p.has_designated_position()) {
    r.designated_position = sim::Vec2{metres(p.designated_position().x()), metres(p.designated_position().y())};
  }
  r.blue_team_on_positive_half = opt<bool>(p.has_blue_team_on_positive_half(), p.blue_team_on_positive_half());
  if (p.has_next_command()) r.next_command = command_from_proto(p.next_command());
  for (const proto::GameEvent& g : p.game_events()) r.game_events.push_back(get_event(g));
  for (const proto::GameEventProposalGroup& pg : p.game_event_proposals()) {
    GameEventProposal g;
    g.id = opt<std::string>(pg.has_id(), pg.id());
    for (const proto::GameEvent& e : pg.game_events()) g.game_events.push_back(get_event(e));
    g.accepted = opt<bool>(pg.has_accepted(), pg.accepted());
    r.game_event_proposals.push_back(std::move(g));
  }
  r.current_action_time_remaining_us = opt<std::int64_t>(p.has_current_action_time_remaining(), p.current_action_time_remaining());
  r.status_message = opt<std::string>(p.has_status_message(), p.status_message());
  return r;
}

namespace {

void set_vec(proto::Vector2* p, sim::Vec2 v) {
  p->set_x(static_cast<float>(v.x));
  p->set_y(static_cast<float>(v.y));
}
void set_vec(proto::Vector3* p, sim::Vec2 v, double z) {
  p->set_x(static_cast<float>(v.x));
  p->set_y(static_cast<float>(v.y));
  p->set_z(static_cast<float>(z));
}
sim::Vec2 get_vec(const proto::Vector2& p) { return {p.x(), p.y()}; }
sim::Vec2 get_vec(const proto::Vector3& p) { return {p.x(), p.y()}; }

}  // namespace

proto::TrackerWrapperPacket to_proto(const TrackerPacket& t) {
  proto::TrackerWrapperPacket p;
  p.set_uuid(t.uuid);
  if (t.source_name) p.set_source_name(*t.source_name);
  if (t.frame) {
    const TrackedFrame& f = *t.frame;
    proto::TrackedFrame* pf = p.mutable_tracked_frame();
    pf->set_frame_number(f.frame_number);
    pf->set_timestamp(f.timestamp);
    for (const TrackedBall& b : f.balls) {
      proto::TrackedBall* pb = pf->add_balls();
      set_vec(pb->mutable_pos(), b.pos, b.z);
      if (b.vel) set_vec(pb->mutable_vel(), *b.vel, b.vz);
      if (b.visibility) pb->set_visibility(static_cast<float>(*b.visibility));
    }
    for (const TrackedRobot& r : f.robots) {
      proto::TrackedRobot* pr = pf->add_robots();
      set_robot_id(pr->mutable_robot_id(), r.team, r.id);
      set_vec(pr->mutable_pos(), r.pos);
      pr->set_orientation(static_cast<float>(r.orientation));
      if (r.vel) set_vec(pr->mutable_vel(), *r.vel);
      if (r.vel_angular) pr->set_vel_angular(static_cast<float>(*r.vel_angular));
      if (r.visibility) pr->set_visibility(static_cast<float>(*r.visibility));
    }
    if (f.kicked_ball) {
      const KickedBall& k = *f.kicked_ball;
      proto::KickedBall* pk = pf->mutable_kicked_ball();
      set_vec(pk->mutable_pos(), k.pos);
      set_vec(pk->mutable_vel(), k.vel, k.vz);
      pk->set_start_timestamp(k.start_timestamp);
      if (k.stop_timestamp) pk->set_stop_timestamp(*k.stop_timestamp);
      if (k.stop_pos) set_vec(pk->mutable_stop_pos(), *k.stop_pos);
      if (k.robot_team || k.robot_id) set_robot_id(pk->mutable_robot_id(), k.robot_team, k.robot_id);
    }
    for (int c : f.capabilities) pf->add_capabilities(static_cast<proto::Capability>(c));
  }
  return p;
}

TrackerPacket from_proto(const proto::TrackerWrapperPacket& p) {
  TrackerPacket t;
  t.uuid = p.uuid();
  t.source_name = opt<std::string>(p.has_source_name(), p.source_name());
  if (p.has_tracked_frame()) {
    const proto::TrackedFrame& pf = p.tracked_frame();
    TrackedFrame f;
    f.frame_number = pf.frame_number();
    f.timestamp = pf.timestamp();
    for (const proto::TrackedBall& pb : pf.balls()) {
      TrackedBall b;
      b.pos = get_vec(pb.pos());
      b.z = pb.pos().z();
      if (pb.has_vel()) {
        b.vel = get_vec(pb.vel());
        b.vz = pb.vel().z();
      }
      b.visibility = opt<double>(pb.has_visibility(), pb.visibility());
      f.balls.push_back(b);
    }
    for (const proto::TrackedRobot& pr : pf.robots()) {
      TrackedRobot r;
      r.team = team_of(pr.robot_id());
      r.id = static_cast<int>(pr.robot_id().id());
      r.pos = get_vec(pr.pos());
      r.orientation = pr.orientation();
      if (pr.has_vel()) r.vel = get_vec(pr.vel());
      r.vel_angular = opt<double>(pr.has_vel_angular(), pr.vel_angular());
      r.visibility = opt<double>(pr.has_visibility(), pr.visibility());
      f.robots.push_back(r);
    }
    if (pf.has_kicked_ball()) {
      const proto::KickedBall& pk = pf.kicked_ball();
      KickedBall k;
      k.pos = get_vec(pk.pos());
      k.vel = get_vec(pk.vel());
      k.vz = pk.vel().z();
      k.start_timestamp = pk.start_timestamp();
      k.stop_timestamp = opt<double>(pk.has_stop_timestamp(), pk.stop_timestamp());
      if (pk.has_stop_pos()) k.stop_pos = get_vec(pk.stop_pos());
      if (pk.has_robot_id()) {
        k.robot_team = team_of(pk.robot_id());
        k.robot_id = opt<int>(pk.robot_id().has_id(), pk.robot_id().id());
      }
      f.kicked_ball = k;
    }
    for (int c : pf.capabilities()) f.capabilities.push_back(c);
    t.frame = f;
  }
  return t;
}

}  // namespace sslrl::net
