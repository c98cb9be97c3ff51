// Golden bytes for every message sslrl sends or parses, written field by field from the official
// layout (field number and wire type; test_support::Wire knows only the encoding rules): our
// decoders read them as an official sender means them, and our encoders produce exactly these
// bytes, so an official decoder reads what we send. Values are exact in float.
#include <gtest/gtest.h>

#include "net/codec.hpp"
#include "wire_layout.hpp"

namespace sslrl::net {
namespace {

using test_support::Wire;

// ---- Vision (ssl-vision messages_robocup_ssl_*.proto) ----

DetectionFrame wire_sample_frame() {
  DetectionFrame f;
  f.frame_number = 7;
  f.t_capture = 1700000000.5;
  f.t_sent = 1700000000.75;
  f.t_capture_camera = 12.25;
  f.camera_id = 2;
  f.balls = {{{1.25, -0.5}, 0.0, 1.0}};
  f.robots = {{sim::Team::blue, 3, {0.5, 0.25}, 1.5, 1.0, 0.15}, {sim::Team::yellow, 0, {-1.0, 2.0}, -0.5, 0.5, 0.0}};
  return f;
}

Wire golden_frame() {
  Wire ball;
  ball.f32(1, 1.0f).f32(3, 1250.0f).f32(4, -500.0f).f32(5, 0.0f).f32(6, 1250.0f).f32(7, -500.0f);
  Wire blue;  // confidence, robot_id, x, y, orientation, pixel_x, pixel_y, height (mm)
  blue.f32(1, 1.0f).uint(2, 3).f32(3, 500.0f).f32(4, 250.0f).f32(5, 1.5f).f32(6, 500.0f).f32(7, 250.0f).f32(8, 150.0f);
  Wire yellow;
  yellow.f32(1, 0.5f).uint(2, 0).f32(3, -1000.0f).f32(4, 2000.0f).f32(5, -0.5f).f32(6, -1000.0f).f32(7, 2000.0f);
  Wire f;
  f.uint(1, 7).f64(2, 1700000000.5).f64(3, 1700000000.75).uint(4, 2).msg(5, ball).msg(6, yellow).msg(7, blue).f64(8, 12.25);
  return f;
}

TEST(WireConformance, DetectionPacketIsTheOfficialLayout) {
  VisionPacket v;
  v.detection = wire_sample_frame();
  v.source = VisionSource::other;
  Wire golden;
  golden.msg(1, golden_frame()).uint(3, 1);  // SSL_WrapperPacket: detection = 1, source = 3 (SSL_SOURCE_OTHER)
  EXPECT_EQ(encode(v), golden.bytes());
  EXPECT_EQ(decode_vision(golden), v);
}

TEST(WireConformance, GeometryPacketIsTheOfficialLayout) {
  // What ssl-vision sends for division B (its field_default_constants.h), without markings: our
  // decoder reads every number in mm and keeps boundary_width_goal_line (16).
  Wire size;
  size.sint_as_int(1, 9000).sint_as_int(2, 6000).sint_as_int(3, 1000).sint_as_int(4, 180).sint_as_int(5, 300)
      .sint_as_int(8, 1000).sint_as_int(9, 2000).sint_as_int(10, 500).sint_as_int(11, 10).sint_as_int(12, 6000)
      .sint_as_int(13, 155).f32(14, 21.5f).f32(15, 90.0f).sint_as_int(16, 600).sint_as_int(17, 300);
  Wire model;
  model.f64(1, -3.0).f64(2, -0.25).f64(3, 0.625);
  Wire models;
  models.msg(1, model);
  Wire geometry;
  geometry.msg(1, size).msg(3, models);
  Wire packet;
  packet.msg(2, geometry);
  const auto v = decode_vision(packet);
  ASSERT_TRUE(v && v->geometry);
  const FieldGeometry& g = *v->geometry;
  EXPECT_EQ(g.field_length, 9.0);
  EXPECT_EQ(g.goal_width, 1.0);
  EXPECT_EQ(g.boundary_width_goal_line, 0.6);
  EXPECT_EQ(g.goal_height, 0.155);
  EXPECT_EQ(g.ball_radius, 0.0215);
  EXPECT_EQ(g.max_robot_radius, 0.09);
  EXPECT_EQ(g.ball_model, (TwoPhaseBallModel{-3.0, -0.25, 0.625}));
  EXPECT_EQ(g.num_lines, 0);

  // Ours: the same numbers in the same fields, then the markings (6, 7); field 16 always sent.
  FieldGeometry ours = g;
  VisionPacket out;
  out.geometry = ours;
  const std::string bytes = encode(out);
  auto back = decode_vision(bytes);
  ASSERT_TRUE(back && back->geometry);
  EXPECT_EQ(back->geometry->num_lines, 12);
  EXPECT_EQ(back->geometry->num_arcs, 1);
  back->geometry->num_lines = back->geometry->num_arcs = 0;
  FieldGeometry expected = g;
  EXPECT_EQ(*back->geometry, expected);
  // The field size as we send it starts with fields 1-5 in their order and wire type 0.
  const std::string head = Wire().sint_as_int(1, 9000).sint_as_int(2, 6000).sint_as_int(3, 1000).sint_as_int(4, 180)
                               .sint_as_int(5, 300).bytes();
  EXPECT_NE(bytes.find(head), std::string::npos);
  EXPECT_NE(bytes.find(Wire().sint_as_int(16, 600).bytes()), std::string::npos);
  EXPECT_NE(bytes.find(Wire().sint_as_int(13, 155).bytes()), std::string::npos);
}

// ---- Simulation protocol (ssl-simulation-protocol) ----

TEST(WireConformance, RobotControlIsTheOfficialLayout) {
  RobotControl c;
  WireRobotCommand local;
  local.id = 2;
  local.move = MoveKind::local;
  local.velocity = {1.5, -0.25};
  local.angular = 2.0;
  local.kick_speed = 5.0;
  WireRobotCommand global;
  global.id = 4;
  global.move = MoveKind::global;
  global.velocity = {0.5, 1.0};
  global.angular = -1.0;
  global.kick_angle = 0.0;
  global.dribbler_speed = 500.0;
  c.commands = {local, global};
  Wire lv;  // MoveLocalVelocity: forward 1, left 2, angular 3
  lv.f32(1, 1.5f).f32(2, -0.25f).f32(3, 2.0f);
  Wire gv;  // MoveGlobalVelocity: x 1, y 2, angular 3
  gv.f32(1, 0.5f).f32(2, 1.0f).f32(3, -1.0f);
  Wire c1, c2;  // RobotCommand: id 1, move_command 2 (local_velocity 2, global_velocity 3), kick_speed 3, kick_angle 4, dribbler_speed 5
  c1.uint(1, 2).msg(2, Wire().msg(2, lv)).f32(3, 5.0f);
  c2.uint(1, 4).msg(2, Wire().msg(3, gv)).f32(4, 0.0f).f32(5, 500.0f);
  Wire golden;
  golden.msg(1, c1).msg(1, c2);
  EXPECT_EQ(encode(c), golden.bytes());
  EXPECT_EQ(decode_robot_control(golden), c);
  // Wheel velocities: front_right 1, back_right 2, back_left 3, front_left 4.
  Wire wheels;
  wheels.uint(1, 0).msg(2, Wire().msg(1, Wire().f32(1, 1.0f).f32(2, 2.0f).f32(3, 3.0f).f32(4, 4.0f)));
  const auto w = decode_robot_control(Wire().msg(1, wheels));
  ASSERT_TRUE(w);
  EXPECT_EQ(w->commands[0].move, MoveKind::wheel);
  EXPECT_EQ(w->commands[0].wheels, (std::array<double, 4>{1.0, 2.0, 3.0, 4.0}));
}

TEST(WireConformance, RobotControlResponseIsTheOfficialLayout) {
  RobotControlResponse r;
  r.errors = {{"UNKNOWN_ROBOT", "blue robot 9 is not on the field"}};
  r.feedback = {{3, true}, {0, false}};
  Wire golden;  // errors 1 {code 1, message 2}, feedback 2 {id 1 (uint32), dribbler_ball_contact 2}
  golden.msg(1, Wire().str(1, "UNKNOWN_ROBOT").str(2, "blue robot 9 is not on the field"))
      .msg(2, Wire().uint(1, 3).boolean(2, true))
      .msg(2, Wire().uint(1, 0).boolean(2, false));
  EXPECT_EQ(encode(r), golden.bytes());
  EXPECT_EQ(decode_robot_control_response(golden), r);
}

TEST(WireConformance, ResponsesOfGrsimAndTheErforceSimulatorAreRead) {
  // grSim: feedback for every commanded robot; the ER-Force simulator: VELOCITY_TYPE errors for
  // global_velocity and feedback with a simulator-specific Any (field 3). Both must reach the
  // user, not be dropped.
  Wire any;
  any.str(1, "type.googleapis.com/sslsim.RobotFeedbackErForce").str(2, std::string("\x08\x01", 2));
  Wire golden;
  golden.msg(1, Wire().str(1, "VELOCITY_TYPE").str(2, "The received message had a velocity type unsupported by this simulator (Robot :0)"))
      .msg(2, Wire().uint(1, 0).boolean(2, false).msg(3, any));
  const auto r = decode_robot_control_response(golden);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->errors.size(), 1u);
  EXPECT_EQ(r->errors[0].code, "VELOCITY_TYPE");
  EXPECT_NE(r->errors[0].message.find("velocity type"), std::string::npos);
  ASSERT_EQ(r->feedback.size(), 1u);
  EXPECT_EQ(r->feedback[0].id, 0);
  // grSim sends an error with a code only.
  const auto g = decode_robot_control_response(Wire().msg(1, Wire().str(1, "GRSIM_UNSUPPORTED_MOVE_COMMAND")));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->errors[0].code, "GRSIM_UNSUPPORTED_MOVE_COMMAND");
}

TEST(WireConformance, SimulatorCommandIsTheOfficialLayout) {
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
  ctl.robots = {r};
  ctl.simulation_speed = 4.0;
  c.control = ctl;
  SimulatorConfig cfg;
  RobotSpecs spec;
  spec.team = sim::Team::blue;
  spec.id = 3;
  spec.radius = 0.09375;
  spec.center_to_dribbler = 0.0625;
  spec.limits = RobotLimits{4.0, std::nullopt, std::nullopt, std::nullopt, 3.5, std::nullopt};
  spec.custom = {pack(RobotSpecErForce{0.0625, 0.0625})};
  cfg.robot_specs = {spec};
  RealismConfigErForce realism;
  realism.stddev_ball_p = 0.0078125;
  realism.vision_delay = 35000000;
  cfg.realism = RealismConfig{{pack(realism)}};
  cfg.vision_port = 10020;
  c.config = cfg;

  // TeleportBall: x 1, y 2, vx 4, vy 5, roll 8. TeleportRobot: id 1 (RobotId: id 1, team 2),
  // x 2, y 3, orientation 4, v_x 5, present 8. SimulatorControl: teleport_ball 1,
  // teleport_robot 2, simulation_speed 3.
  Wire ball;
  ball.f32(1, 1.5f).f32(2, -0.5f).f32(4, 0.25f).f32(5, 0.0f).boolean(8, true);
  Wire robot;
  robot.msg(1, Wire().uint(1, 2).uint(2, 1)).f32(2, -1.0f).f32(3, 0.5f).f32(4, 1.5f).f32(5, 0.5f).boolean(8, true);
  Wire control;
  control.msg(1, ball).msg(2, robot).f32(3, 4.0f);
  // RobotSpecErForce: shoot_radius 1, dribbler_width 3 (2 is reserved).
  const std::string erforce = Wire().f32(1, 0.0625f).f32(3, 0.0625f).bytes();
  // RobotSpecs: id 1, radius 2, center_to_dribbler 9, limits 10 (acc_speedup_absolute_max 1,
  // vel_absolute_max 5), custom 14 (google.protobuf.Any: type_url 1, value 2).
  Wire specs;
  specs.msg(1, Wire().uint(1, 3).uint(2, 2)).f32(2, 0.09375f).f32(9, 0.0625f)
      .msg(10, Wire().f32(1, 4.0f).f32(5, 3.5f))
      .msg(14, Wire().str(1, "type.googleapis.com/sslsim.RobotSpecErForce").str(2, erforce));
  // RealismConfigErForce: stddev_ball_p 1 (float), vision_delay 13 (int64). RealismConfig: custom 1.
  const std::string realism_bytes = Wire().f32(1, 0.0078125f).sint_as_int(13, 35000000).bytes();
  Wire config;  // SimulatorConfig: robot_specs 2, realism_config 3, vision_port 4
  config.msg(2, specs).msg(3, Wire().msg(1, Wire().str(1, "type.googleapis.com/RealismConfigErForce").str(2, realism_bytes)))
      .uint(4, 10020);
  Wire golden;
  golden.msg(1, control).msg(2, config);
  EXPECT_EQ(encode(c), golden.bytes());
  const auto back = decode_simulator_command(golden);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, c);
  EXPECT_EQ(unpack_robot_spec_erforce(back->config->robot_specs[0].custom[0]), (RobotSpecErForce{0.0625, 0.0625}));
  EXPECT_EQ(unpack_realism_erforce(back->config->realism->custom[0]), realism);
}

TEST(WireConformance, ErforceCustomTypesAreReadUnderEitherName) {
  const std::string spec = Wire().f32(1, 0.0625f).f32(3, 0.0625f).bytes();
  for (const char* url : {"type.googleapis.com/sslsim.RobotSpecErForce", "type.googleapis.com/RobotSpecErForce"}) {
    EXPECT_EQ(unpack_robot_spec_erforce({url, spec}), (RobotSpecErForce{0.0625, 0.0625})) << url;
  }
  EXPECT_FALSE(unpack_robot_spec_erforce({"type.googleapis.com/sslsim.RobotSpecTigers", spec}));
  EXPECT_FALSE(unpack_realism_erforce({"type.googleapis.com/sslsim.RobotSpecErForce", spec}));
}

TEST(WireConformance, SimulatorResponseIsTheOfficialLayout) {
  SimulatorResponse r;
  r.errors = {{"OUTSIDE_FIELD", "ball: (9.000, 0.000) m is outside the walls"}, {"CODE_ONLY", ""}};
  Wire golden;
  golden.msg(1, Wire().str(1, "OUTSIDE_FIELD").str(2, "ball: (9.000, 0.000) m is outside the walls")).msg(1, Wire().str(1, "CODE_ONLY"));
  EXPECT_EQ(encode(r), golden.bytes());
  EXPECT_EQ(decode_simulator_response(golden), r);
}

// ---- grSim (grSim_Packet.proto, grSim_Commands.proto, grSim_Replacement.proto) ----

TEST(WireConformance, GrsimPacketIsTheOfficialLayout) {
  GrsimPacket p;
  GrsimRobotCommand r;
  r.id = 1;
  r.kick_speed_x = 4.0;
  r.vel_tangent = 1.0;
  r.vel_normal = -0.5;
  r.vel_angular = 2.0;
  p.commands = GrsimCommands{12.5, true, {r}};
  GrsimReplacement rep;
  rep.ball = GrsimBallReplacement{0.5, -0.25, 1.0, std::nullopt};
  rep.robots = {{1.0, 2.0, 90.0, 3, false, std::nullopt}};
  p.replacement = rep;
  Wire cmd;  // id 1, kickspeedx 2, kickspeedz 3, veltangent 4, velnormal 5, velangular 6, spinner 7, wheelsspeed 8
  cmd.uint(1, 1).f32(2, 4.0f).f32(3, 0.0f).f32(4, 1.0f).f32(5, -0.5f).f32(6, 2.0f).boolean(7, false).boolean(8, false);
  Wire commands;  // timestamp 1 (double), isteamyellow 2, robot_commands 3
  commands.f64(1, 12.5).boolean(2, true).msg(3, cmd);
  Wire ball;  // x 1, y 2, vx 3, vy 4 (double)
  ball.f64(1, 0.5).f64(2, -0.25).f64(3, 1.0);
  Wire robot;  // x 1, y 2, dir 3 (double, degrees), id 4, yellowteam 5
  robot.f64(1, 1.0).f64(2, 2.0).f64(3, 90.0).uint(4, 3).boolean(5, false);
  Wire golden;
  golden.msg(1, commands).msg(2, Wire().msg(1, ball).msg(2, robot));
  EXPECT_EQ(encode(p), golden.bytes());
  EXPECT_EQ(decode_grsim(golden), p);
}

// ---- Referee (ssl-game-controller state/ssl_gc_referee_message.proto) ----

TEST(WireConformance, RefereeMessageIsTheOfficialLayout) {
  // A game event as the game controller sends it: ball_left_field_touch_line 6 (by_team 1),
  // type 40, origin 41.
  const std::string event = Wire().msg(6, Wire().uint(1, 2)).uint(40, 6).str(41, "TIGERs AutoRef").bytes();
  Referee r;
  r.source_identifier = "gc";
  r.match_type = 3;
  r.packet_timestamp_us = 1700000000123456;
  r.stage = 1;
  r.stage_time_left_us = -1500000;
  r.command = RefereeCommand::stop;
  r.command_counter = 42;
  r.command_timestamp_us = 1700000000000000;
  r.yellow.name = "Y";
  r.yellow.score = 2;
  r.yellow.yellow_card_times_us = {1000000, 5};
  r.yellow.yellow_cards = 2;
  r.yellow.timeouts = 4;
  r.yellow.timeout_time_us = 300000000;
  r.yellow.foul_counter = 3;
  r.yellow.can_place_ball = true;
  r.yellow.bot_substitution_allowed = false;
  r.yellow.hull_color = 2;
  r.blue.name = "B";
  r.blue.timeouts = 4;
  r.blue.timeout_time_us = 300000000;
  r.blue.goalkeeper = 1;
  r.designated_position = sim::Vec2{1.5, -0.25};
  r.blue_team_on_positive_half = true;
  r.next_command = RefereeCommand::force_start;
  r.current_action_time_remaining_us = 25000000;
  r.game_events = {{6, event}};
  r.game_event_proposals = {{"p", {{6, event}}, false}};
  r.status_message = "stop";

  // TeamInfo: name 1, score 2, red_cards 3, yellow_card_times 4 (packed), yellow_cards 5,
  // timeouts 6, timeout_time 7, goalkeeper 8, foul_counter 9, can_place_ball 12,
  // bot_substitution_allowed 16, hull_color 19.
  Wire yellow;
  yellow.str(1, "Y").uint(2, 2).uint(3, 0).packed(4, {1000000, 5}).uint(5, 2).uint(6, 4).uint(7, 300000000).uint(8, 0)
      .uint(9, 3).boolean(12, true).boolean(16, false).uint(19, 2);
  Wire blue;
  blue.str(1, "B").uint(2, 0).uint(3, 0).uint(5, 0).uint(6, 4).uint(7, 300000000).uint(8, 1);
  // Referee: packet_timestamp 1, stage 2, stage_time_left 3 (sint64), command 4, command_counter
  // 5, command_timestamp 6, yellow 7, blue 8, designated_position 9 (mm), blue_team_on_positive_half
  // 10, next_command 12, current_action_time_remaining 15, game_events 16, game_event_proposals 17
  // (id 3, game_events 1, accepted 2), source_identifier 18, match_type 19, status_message 20.
  Wire golden;
  golden.uint(1, 1700000000123456).uint(2, 1).zigzag(3, -1500000).uint(4, 1).uint(5, 42).uint(6, 1700000000000000)
      .msg(7, yellow).msg(8, blue).msg(9, Wire().f32(1, 1500.0f).f32(2, -250.0f)).boolean(10, true).uint(12, 3)
      .sint_as_int(15, 25000000).str(16, event).msg(17, Wire().str(1, event).boolean(2, false).str(3, "p"))
      .str(18, "gc").uint(19, 3).str(20, "stop");
  EXPECT_EQ(encode(r), golden.bytes());
  EXPECT_EQ(decode_referee(golden), r);
}

TEST(WireConformance, RefereeMessageWithOnlyTheRequiredFieldsIsRead) {
  // The game controller's oldest form: nothing but the required fields (TeamInfo 1-3, 5-8).
  Wire team;
  team.str(1, "T").uint(2, 0).uint(3, 0).uint(5, 0).uint(6, 4).uint(7, 300000000).uint(8, 0);
  Wire golden;
  golden.uint(1, 1).uint(2, 0).uint(4, 0).uint(5, 0).uint(6, 1).msg(7, team).msg(8, team);
  const auto r = decode_referee(golden);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->command, RefereeCommand::halt);
  EXPECT_FALSE(r->blue_team_on_positive_half);
  // Without a required field (command_counter 5) it is not a referee message.
  Wire missing;
  missing.uint(1, 1).uint(2, 0).uint(4, 0).uint(6, 1).msg(7, team).msg(8, team);
  EXPECT_FALSE(decode_referee(missing));
}

// ---- Tracked vision (ssl-game-controller tracker/, ssl-vision *_tracked.proto) ----

TEST(WireConformance, TrackerPacketIsTheOfficialLayout) {
  TrackerPacket t;
  t.uuid = "u1";
  t.source_name = "sslrl";
  TrackedFrame f;
  f.frame_number = 12;
  f.timestamp = 1700000000.5;
  f.balls = {{{1.25, -0.5}, 0.0, sim::Vec2{2.0, 0.5}, 0.0, 1.0}};
  f.robots = {{sim::Team::yellow, 3, {-1.0, 0.25}, 1.5, sim::Vec2{0.5, 0.0}, 2.0, 0.75}};
  KickedBall k;
  k.pos = {1.0, 0.0};
  k.vel = {4.0, 0.5};
  k.start_timestamp = 1700000000.25;
  k.stop_pos = sim::Vec2{4.5, 0.5};
  k.robot_team = sim::Team::blue;
  k.robot_id = 0;
  f.kicked_ball = k;
  f.capabilities = {3};
  t.frame = f;
  // Vector2: x 1, y 2; Vector3: x 1, y 2, z 3 (float, m). TrackedBall: pos 1, vel 2, visibility 3.
  // TrackedRobot: robot_id 1, pos 2, orientation 3, vel 4, vel_angular 5, visibility 6.
  // KickedBall: pos 1, vel 2, start_timestamp 3 (double), stop_pos 5, robot_id 6.
  // TrackedFrame: frame_number 1, timestamp 2 (double), balls 3, robots 4, kicked_ball 5,
  // capabilities 6 (repeated enum, not packed). TrackerWrapperPacket: uuid 1, source_name 2,
  // tracked_frame 3.
  Wire ball;
  ball.msg(1, Wire().f32(1, 1.25f).f32(2, -0.5f).f32(3, 0.0f)).msg(2, Wire().f32(1, 2.0f).f32(2, 0.5f).f32(3, 0.0f)).f32(3, 1.0f);
  Wire robot;
  robot.msg(1, Wire().uint(1, 3).uint(2, 1)).msg(2, Wire().f32(1, -1.0f).f32(2, 0.25f)).f32(3, 1.5f)
      .msg(4, Wire().f32(1, 0.5f).f32(2, 0.0f)).f32(5, 2.0f).f32(6, 0.75f);
  Wire kicked;
  kicked.msg(1, Wire().f32(1, 1.0f).f32(2, 0.0f)).msg(2, Wire().f32(1, 4.0f).f32(2, 0.5f).f32(3, 0.0f)).f64(3, 1700000000.25)
      .msg(5, Wire().f32(1, 4.5f).f32(2, 0.5f)).msg(6, Wire().uint(1, 0).uint(2, 2));
  Wire frame;
  frame.uint(1, 12).f64(2, 1700000000.5).msg(3, ball).msg(4, robot).msg(5, kicked).uint(6, 3);
  Wire golden;
  golden.str(1, "u1").str(2, "sslrl").msg(3, frame);
  EXPECT_EQ(encode(t), golden.bytes());
  EXPECT_EQ(decode_tracked(golden), t);
  // ssl-vision's variant of the file makes RobotId's id and team_color required; we always send
  // both, and a frame without the optional parts is read.
  const auto minimal = decode_tracked(Wire().str(1, "x").msg(3, Wire().uint(1, 1).f64(2, 2.0)));
  ASSERT_TRUE(minimal && minimal->frame);
  EXPECT_TRUE(minimal->frame->balls.empty());
}

// ---- The type of a field is part of the layout ----

TEST(WireConformance, AFieldOfAnotherWireTypeIsNotTakenForTheOfficialOne) {
  // RobotFeedback.id is a uint32 (varint). The early draft's RobotId message (length-delimited)
  // in field 1 leaves the required id unset: refused, as official decoders refuse it.
  EXPECT_FALSE(decode_robot_control_response(Wire().msg(2, Wire().msg(1, Wire().uint(1, 3).uint(2, 2)))));
  // SimulatorError.message is field 2, a string: the draft's enum in 2 is not a message.
  const auto e = decode_simulator_response(Wire().msg(1, Wire().str(1, "X").uint(2, 3)));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->errors[0].message, "");
  // The vision packet's t_capture is a double (fixed64); a float (fixed32) there is not it.
  EXPECT_FALSE(decode_vision(Wire().msg(1, Wire().uint(1, 1).f32(2, 1.0f).f64(3, 1.0).uint(4, 0))));
}

}  // namespace
}  // namespace sslrl::net
