// Every converter, both ways: our type -> protobuf -> our type gives the value back, and a
// message built by hand the way other SSL software sends it survives protobuf -> ours ->
// protobuf byte for byte. Test values are exact in float and in whole millimetres, so the
// round trips are compared with ==.
#include "net/convert.hpp"

#include <gtest/gtest.h>

#include "wire_helpers.hpp"

#include <google/protobuf/util/message_differencer.h>

namespace sslrl::net {
namespace {

using test_support::wire;

template <class P>
std::string bytes(const P& p) {
  std::string s;
  p.SerializeToString(&s);
  return s;
}

DetectionFrame sample_frame() {
  DetectionFrame f;
  f.frame_number = 4711;
  f.t_capture = 1700000000.25;
  f.t_sent = 1700000000.5;
  f.camera_id = 3;
  f.balls = {{{1.25, -0.375}, 0.0, 0.75}, {{-2.5, 1.5}, 0.125, 1.0}};
  f.robots = {{sim::Team::blue, 0, {-1.0, 0.5}, 0.5, 1.0, 0.15},
              {sim::Team::blue, 7, {2.0, -1.25}, -1.25, 0.5, 0.0},
              {sim::Team::yellow, 3, {0.25, 0.125}, 3.0, 1.0, 0.125}};
  return f;
}

TEST(DetectionFrameConversion, RoundTripsThroughProtobufInMillimetres) {
  const DetectionFrame f = sample_frame();
  const proto::SSL_DetectionFrame p = to_proto(f);
  EXPECT_FLOAT_EQ(p.balls(0).x(), 1250.0f);   // mm on the wire
  EXPECT_FLOAT_EQ(p.balls(0).y(), -375.0f);
  ASSERT_EQ(p.robots_blue_size(), 2);
  ASSERT_EQ(p.robots_yellow_size(), 1);
  EXPECT_EQ(p.robots_yellow(0).robot_id(), 3u);
  EXPECT_EQ(from_proto(p), f);
}

TEST(DetectionFrameConversion, ProtobufFromOtherSoftwareRoundTripsByteForByte) {
  proto::SSL_DetectionFrame p;
  p.set_frame_number(9);
  p.set_t_capture(12.5);
  p.set_t_sent(12.75);
  p.set_camera_id(1);
  auto* b = p.add_balls();
  b->set_confidence(0.5f);
  b->set_x(-100.0f);
  b->set_y(250.0f);
  b->set_z(0.0f);
  b->set_pixel_x(-100.0f);
  b->set_pixel_y(250.0f);
  auto* r = p.add_robots_blue();
  r->set_confidence(1.0f);
  r->set_robot_id(5);
  r->set_x(1000.0f);
  r->set_y(-2000.0f);
  r->set_orientation(1.5f);
  r->set_pixel_x(1000.0f);
  r->set_pixel_y(-2000.0f);
  r->set_height(150.0f);
  EXPECT_EQ(bytes(to_proto(from_proto(p))), bytes(p));
}

FieldGeometry sample_geometry() {
  FieldGeometry g;
  g.field_length = 9.0;
  g.field_width = 6.0;
  g.goal_width = 1.0;
  g.goal_depth = 0.18;
  g.boundary_width = 0.3;
  g.boundary_width_goal_line = 0.6;
  g.penalty_area_depth = 1.0;
  g.penalty_area_width = 2.0;
  g.center_circle_radius = 0.5;
  g.line_thickness = 0.01;
  g.goal_center_to_penalty_mark = 6.0;
  g.goal_height = 0.16;
  g.ball_radius = 0.0215;
  g.max_robot_radius = 0.09;
  g.ball_model = TwoPhaseBallModel{-3.43, -0.49, 5.0 / 7.0};
  g.num_lines = 12;
  g.num_arcs = 1;
  return g;
}

TEST(GeometryConversion, RoundTripsWithMarkingsGenerated) {
  const FieldGeometry g = sample_geometry();
  const proto::SSL_GeometryData p = to_proto(g);
  EXPECT_EQ(p.field().field_length(), 9000);
  EXPECT_EQ(p.field().goal_width(), 1000);
  EXPECT_EQ(p.field().boundary_width_goal_line(), 600);
  EXPECT_EQ(p.field().field_lines_size(), 12);
  EXPECT_EQ(p.field().field_arcs(0).type(), proto::CenterCircle);
  EXPECT_DOUBLE_EQ(p.models().straight_two_phase().acc_roll(), -0.49);
  FieldGeometry back = from_proto(p);
  // ball_radius and max_robot_radius are float mm on the wire.
  EXPECT_NEAR(back.ball_radius, g.ball_radius, 1e-9);
  EXPECT_NEAR(back.max_robot_radius, g.max_robot_radius, 1e-9);
  back.ball_radius = g.ball_radius;
  back.max_robot_radius = g.max_robot_radius;
  EXPECT_EQ(back, g);
}

TEST(WrapperConversion, RoundTripsDetectionAndGeometry) {
  VisionPacket v;
  v.detection = sample_frame();
  EXPECT_EQ(from_proto(to_proto(v)), v);
  VisionPacket only_geometry;
  FieldGeometry g = sample_geometry();
  g.ball_radius = 0.025;       // exact in float mm
  g.max_robot_radius = 0.0875;
  only_geometry.geometry = g;
  const VisionPacket back = from_proto(to_proto(only_geometry));
  EXPECT_FALSE(back.detection.has_value());
  EXPECT_EQ(back, only_geometry);
}

TEST(RobotControlConversion, RoundTripsEveryMoveKind) {
  RobotControl c;
  WireRobotCommand local = wire(1, MoveKind::local, {1.5, -0.25}, 2.0);
  local.kick_speed = 5.0;
  WireRobotCommand global = wire(2, MoveKind::global, {-0.5, 0.75}, -1.0);
  global.kick_angle = 45.0;
  global.dribbler_speed = 1000.0;
  WireRobotCommand wheel = wire(3, MoveKind::wheel);
  wheel.wheels = {1.0, -1.0, 0.5, -0.5};
  WireRobotCommand none = wire(15, MoveKind::none);
  c.commands = {local, global, wheel, none};
  const proto::RobotControl p = to_proto(c);
  EXPECT_TRUE(p.robot_commands(0).move_command().has_local_velocity());
  EXPECT_TRUE(p.robot_commands(1).move_command().has_global_velocity());
  EXPECT_TRUE(p.robot_commands(2).move_command().has_wheel_velocity());
  EXPECT_FALSE(p.robot_commands(3).has_move_command());
  EXPECT_EQ(from_proto(p), c);
}

TEST(RobotControlResponseConversion, RoundTripsErrorsAndFeedback) {
  RobotControlResponse r;
  r.errors = {{"UNSUPPORTED_WHEEL_VELOCITY", Capability::wheel_velocity, "no wheels"}, {"X", Capability::none, "y"}};
  r.feedback = {{sim::Team::yellow, 4, true}, {sim::Team::blue, 0, false}};
  const proto::RobotControlResponse p = to_proto(r);
  EXPECT_EQ(p.errors(0).unsupported_capability(), proto::SIMULATOR_CAPABILITY_MOVE_WHEEL_VELOCITY);
  EXPECT_EQ(p.feedback(0).id().team(), proto::YELLOW);
  EXPECT_EQ(from_proto(p), r);
}

TEST(SimulatorCommandConversion, RoundTripsTeleportsSpeedAndConfig) {
  SimulatorCommand c;
  SimulatorControl ctl;
  ctl.ball = TeleportBall{1.5, -0.5, std::nullopt, 0.25, 0.0, std::nullopt, false, true, false};
  TeleportRobot r;
  r.team = sim::Team::yellow;
  r.id = 2;
  r.x = -1.0;
  r.y = 0.5;
  r.orientation = 1.5;
  r.vx = 0.5;
  r.present = true;
  TeleportRobot gone;
  gone.id = 9;
  gone.present = false;
  ctl.robots = {r, gone};
  ctl.simulation_speed = 4.0;
  c.control = ctl;
  SimulatorConfig cfg;
  cfg.vision_port = 10020;
  cfg.realism = true;
  cfg.robot_specs = 2;
  c.config = cfg;
  const proto::SimulatorCommand p = to_proto(c);
  EXPECT_FLOAT_EQ(p.control().teleport_ball().x(), 1.5f);  // m in the simulation protocol
  EXPECT_EQ(p.control().teleport_robot(1).present(), false);
  EXPECT_EQ(from_proto(p), c);
}

TEST(SimulatorResponseConversion, RoundTrips) {
  SimulatorResponse r;
  r.errors = {{"UNSUPPORTED_GEOMETRY_CHANGE", Capability::none, "restart"}};
  EXPECT_EQ(from_proto(to_proto(r)), r);
}

TEST(GrsimPacketConversion, RoundTripsCommandsAndReplacement) {
  GrsimPacket g;
  GrsimRobotCommand a;
  a.id = 1;
  a.kick_speed_x = 4.0;
  a.vel_tangent = 1.0;
  a.vel_normal = -0.5;
  a.vel_angular = 2.0;
  GrsimRobotCommand w;
  w.id = 2;
  w.spinner = true;
  w.wheels_speed = true;
  w.wheels = {1.0, 2.0, 3.0, 4.0};
  g.commands = GrsimCommands{12.5, true, {a, w}};
  GrsimReplacement rep;
  rep.ball = GrsimBallReplacement{0.5, -0.25, 1.0, std::nullopt};
  rep.robots = {{1.0, 2.0, 90.0, 3, false, std::nullopt}, {-1.0, 0.0, -45.0, 4, true, false}};
  g.replacement = rep;
  const proto::grSim_Packet p = to_proto(g);
  EXPECT_TRUE(p.commands().isteamyellow());
  EXPECT_DOUBLE_EQ(p.replacement().robots(0).dir(), 90.0);  // degrees in grSim
  EXPECT_EQ(from_proto(p), g);
}

TEST(RefereeConversion, RoundTripsTheBasics) {
  Referee r;
  r.packet_timestamp_us = 1700000000123456;
  r.stage = 1;
  r.command = 16;
  r.command_counter = 42;
  r.command_timestamp_us = 1700000000000000;
  r.yellow = {"Yellows", 2, 0, 1, 4, 300000000, 0};
  r.blue = {"sslrl", 3, 1, 0, 3, 250000000, 1};
  r.designated_position = sim::Vec2{1.5, -0.25};
  r.blue_team_on_positive_half = false;
  const proto::Referee p = to_proto(r);
  EXPECT_FLOAT_EQ(p.designated_position().x(), 1500.0f);  // mm
  EXPECT_EQ(p.command(), proto::Referee::BALL_PLACEMENT_YELLOW);
  EXPECT_EQ(from_proto(p), r);
}

}  // namespace
}  // namespace sslrl::net
