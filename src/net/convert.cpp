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
// UNKNOWN is read as blue; callers that care check has_team() first.
sim::Team from_proto(proto::Team t) { return t == proto::YELLOW ? sim::Team::yellow : sim::Team::blue; }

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

proto::SimulatorCapability to_proto(Capability c) {
  return static_cast<proto::SimulatorCapability>(static_cast<int>(c));
}

}  // namespace

proto::SSL_DetectionFrame to_proto(const DetectionFrame& f) {
  proto::SSL_DetectionFrame p;
  p.set_frame_number(f.frame_number);
  p.set_t_capture(f.t_capture);
  p.set_t_sent(f.t_sent);
  p.set_camera_id(f.camera_id);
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
  if (mm_int(g.boundary_width_goal_line) != mm_int(g.boundary_width)) {
    f->set_boundary_width_goal_line(mm_int(g.boundary_width_goal_line));
  }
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
  return p;
}

VisionPacket from_proto(const proto::SSL_WrapperPacket& p) {
  VisionPacket v;
  if (p.has_detection()) v.detection = from_proto(p.detection());
  if (p.has_geometry()) v.geometry = from_proto(p.geometry());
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
        m->set_vel_x(static_cast<float>(w.velocity.x));
        m->set_vel_y(static_cast<float>(w.velocity.y));
        m->set_vel_angular(static_cast<float>(w.angular));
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
        w.velocity = {v.vel_x(), v.vel_y()};
        w.angular = v.vel_angular();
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
  p.set_code(e.code);
  if (e.unsupported != Capability::none) p.set_unsupported_capability(to_proto(e.unsupported));
  p.set_message(e.message);
  return p;
}

SimulatorError from_proto(const proto::SimulatorError& p) {
  SimulatorError e;
  e.code = p.code();
  if (p.has_unsupported_capability()) e.unsupported = static_cast<Capability>(static_cast<int>(p.unsupported_capability()));
  e.message = p.message();
  return e;
}

proto::RobotControlResponse to_proto(const RobotControlResponse& r) {
  proto::RobotControlResponse p;
  for (const SimulatorError& e : r.errors) *p.add_errors() = to_proto(e);
  for (const RobotFeedback& f : r.feedback) {
    proto::RobotFeedback* pf = p.add_feedback();
    pf->mutable_id()->set_id(static_cast<std::uint32_t>(f.id));
    pf->mutable_id()->set_team(to_proto(f.team));
    pf->set_dribbler_ball_contact(f.dribbler_ball_contact);
  }
  return p;
}

RobotControlResponse from_proto(const proto::RobotControlResponse& p) {
  RobotControlResponse r;
  for (const auto& e : p.errors()) r.errors.push_back(from_proto(e));
  for (const auto& f : p.feedback()) {
    r.feedback.push_back({from_proto(f.id().team()), static_cast<int>(f.id().id()), f.dribbler_ball_contact()});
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
    r->mutable_id()->set_id(static_cast<std::uint32_t>(t.id));
    r->mutable_id()->set_team(to_proto(t.team));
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
    t.team = from_proto(r.id().team());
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

proto::SimulatorCommand to_proto(const SimulatorCommand& c) {
  proto::SimulatorCommand p;
  if (c.control) *p.mutable_control() = to_proto(*c.control);
  if (c.config) {
    proto::SimulatorConfig* cfg = p.mutable_config();
    if (c.config->geometry) *cfg->mutable_geometry() = to_proto(*c.config->geometry);
    for (int i = 0; i < c.config->robot_specs; ++i) {
      proto::RobotSpecs* s = cfg->add_robot_specs();
      s->mutable_id()->set_id(static_cast<std::uint32_t>(i));
      s->mutable_id()->set_team(proto::BLUE);
    }
    if (c.config->realism) cfg->mutable_realism_config();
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
    cfg.robot_specs = pc.robot_specs_size();
    cfg.realism = pc.has_realism_config();
    if (pc.has_vision_port()) cfg.vision_port = pc.vision_port();
    c.config = cfg;
  }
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
  p->set_yellow_cards(static_cast<std::uint32_t>(t.yellow_cards));
  p->set_timeouts(static_cast<std::uint32_t>(t.timeouts));
  p->set_timeout_time(static_cast<std::uint32_t>(t.timeout_time_us));
  p->set_goalkeeper(static_cast<std::uint32_t>(t.goalkeeper));
}
RefereeTeam get_team(const proto::Referee::TeamInfo& p) {
  return {p.name(), static_cast<int>(p.score()), static_cast<int>(p.red_cards()),
          static_cast<int>(p.yellow_cards()), static_cast<int>(p.timeouts()),
          static_cast<std::int64_t>(p.timeout_time()), static_cast<int>(p.goalkeeper())};
}
}  // namespace

proto::Referee to_proto(const Referee& r) {
  proto::Referee p;
  p.set_packet_timestamp(r.packet_timestamp_us);
  p.set_stage(static_cast<proto::Referee::Stage>(r.stage));
  p.set_command(static_cast<proto::Referee::Command>(r.command));
  p.set_command_counter(r.command_counter);
  p.set_command_timestamp(r.command_timestamp_us);
  set_team(p.mutable_yellow(), r.yellow);
  set_team(p.mutable_blue(), r.blue);
  if (r.designated_position) {
    p.mutable_designated_position()->set_x(mm(r.designated_position->x));
    p.mutable_designated_position()->set_y(mm(r.designated_position->y));
  }
  if (r.blue_team_on_positive_half) p.set_blue_team_on_positive_half(*r.blue_team_on_positive_half);
  return p;
}

Referee from_proto(const proto::Referee& p) {
  Referee r;
  r.packet_timestamp_us = p.packet_timestamp();
  r.stage = static_cast<int>(p.stage());
  r.command = static_cast<int>(p.command());
  r.command_counter = p.command_counter();
  r.command_timestamp_us = p.command_timestamp();
  r.yellow = get_team(p.yellow());
  r.blue = get_team(p.blue());
  if (p.has_designated_position()) {
    r.designated_position = sim::Vec2{metres(p.designated_position().x()), metres(p.designated_position().y())};
  }
  if (p.has_blue_team_on_positive_half()) r.blue_team_on_positive_half = p.blue_team_on_positive_half();
  return r;
}

}  // namespace sslrl::net
