#pragma once
// sslrl's own view of the SSL messages it speaks: plain structs in SI units (m, s, rad, m/s)
// and the field frame of sim/ (origin at the centre spot, +x toward the goal the blue team
// attacks). net/convert.hpp maps them to and from the protobuf types, which never leave net/;
// net/codec.hpp turns them into bytes and back. Optional wire fields are std::optional here
// when sslrl's behaviour depends on whether they were sent.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/model.hpp"
#include "sim/state.hpp"
#include "sim/vec2.hpp"

namespace sslrl::net {

// ---- Vision (SSL_WrapperPacket) ----

struct DetectedBall {
  sim::Vec2 pos;               // m, field frame
  double z = 0.0;              // m, height
  double confidence = 1.0;     // [0, 1]
  friend bool operator==(const DetectedBall&, const DetectedBall&) = default;
};

struct DetectedRobot {
  sim::Team team = sim::Team::blue;
  int id = 0;
  sim::Vec2 pos;               // m, field frame
  double orientation = 0.0;    // rad, counter-clockwise from +x
  double confidence = 1.0;
  double height = 0.0;         // m, 0: not sent
  friend bool operator==(const DetectedRobot&, const DetectedRobot&) = default;
};

struct DetectionFrame {
  std::uint32_t frame_number = 0;
  double t_capture = 0.0;      // s, unix time the picture was taken
  double t_sent = 0.0;         // s, unix time the frame left the vision system
  std::uint32_t camera_id = 0;
  std::vector<DetectedBall> balls;
  std::vector<DetectedRobot> robots;  // blue, then yellow (the wire keeps the teams apart)
  friend bool operator==(const DetectionFrame&, const DetectionFrame&) = default;
};

struct TwoPhaseBallModel {
  double acc_slide = 0.0;      // m/s^2, negative
  double acc_roll = 0.0;       // m/s^2, negative
  double k_switch = 0.0;       // share of the kick speed at which rolling starts
  friend bool operator==(const TwoPhaseBallModel&, const TwoPhaseBallModel&) = default;
};

// The geometry sslrl sends and understands; lengths in m (whole millimetres on the wire).
struct FieldGeometry {
  double field_length = 0.0;
  double field_width = 0.0;
  double goal_width = 0.0;
  double goal_depth = 0.0;
  double boundary_width = 0.0;           // touch line to wall
  double boundary_width_goal_line = 0.0; // goal line to wall (sent only when it differs)
  double penalty_area_depth = 0.0;
  double penalty_area_width = 0.0;
  double center_circle_radius = 0.0;
  double line_thickness = 0.0;
  double goal_center_to_penalty_mark = 0.0;
  double goal_height = 0.0;
  double ball_radius = 0.0;
  double max_robot_radius = 0.0;
  std::optional<TwoPhaseBallModel> ball_model;
  int num_lines = 0;           // markings on the wire (decoded count; generated on encode)
  int num_arcs = 0;
  friend bool operator==(const FieldGeometry&, const FieldGeometry&) = default;
};

struct VisionPacket {
  std::optional<DetectionFrame> detection;
  std::optional<FieldGeometry> geometry;
  friend bool operator==(const VisionPacket&, const VisionPacket&) = default;
};

// ---- Simulation protocol: robot control (ports 10301 blue, 10302 yellow) ----

enum class MoveKind : std::uint8_t { none, wheel, local, global };

struct WireRobotCommand {
  int id = 0;
  MoveKind move = MoveKind::none;
  sim::Vec2 velocity;          // m/s: local (forward, left) or global (x, y)
  double angular = 0.0;        // rad/s
  std::array<double, 4> wheels{};  // m/s: front right, back right, back left, front left
  std::optional<double> kick_speed;     // m/s
  std::optional<double> kick_angle;     // deg, 0 straight
  std::optional<double> dribbler_speed; // rpm
  friend bool operator==(const WireRobotCommand&, const WireRobotCommand&) = default;
};

struct RobotControl {
  std::vector<WireRobotCommand> commands;
  friend bool operator==(const RobotControl&, const RobotControl&) = default;
};

// SimulatorCapability values of the protocol.
enum class Capability : int { none = 0, unknown = 1, wheel_velocity = 2, local_velocity = 3, global_velocity = 4 };

struct SimulatorError {
  std::string code;
  Capability unsupported = Capability::none;
  std::string message;
  friend bool operator==(const SimulatorError&, const SimulatorError&) = default;
};

struct RobotFeedback {
  sim::Team team = sim::Team::blue;
  int id = 0;
  bool dribbler_ball_contact = false;
  friend bool operator==(const RobotFeedback&, const RobotFeedback&) = default;
};

struct RobotControlResponse {
  std::vector<SimulatorError> errors;
  std::vector<RobotFeedback> feedback;
  friend bool operator==(const RobotControlResponse&, const RobotControlResponse&) = default;
};

// ---- Simulation protocol: simulator control (port 10300) ----

struct TeleportBall {
  std::optional<double> x, y, z;     // m
  std::optional<double> vx, vy, vz;  // m/s
  bool teleport_safely = false;
  bool roll = false;
  bool by_force = false;
  friend bool operator==(const TeleportBall&, const TeleportBall&) = default;
};

struct TeleportRobot {
  sim::Team team = sim::Team::blue;
  int id = 0;
  std::optional<double> x, y;        // m
  std::optional<double> orientation; // rad
  double vx = 0.0, vy = 0.0;         // m/s, field frame
  double v_angular = 0.0;            // rad/s
  std::optional<bool> present;
  bool by_force = false;
  friend bool operator==(const TeleportRobot&, const TeleportRobot&) = default;
};

struct SimulatorControl {
  std::optional<TeleportBall> ball;
  std::vector<TeleportRobot> robots;
  std::optional<double> simulation_speed;  // 1: real time
  friend bool operator==(const SimulatorControl&, const SimulatorControl&) = default;
};

// What a SimulatorConfig asks for. sslrl applies vision_port and answers the rest with errors.
struct SimulatorConfig {
  std::optional<FieldGeometry> geometry;
  int robot_specs = 0;               // number of RobotSpecs entries
  bool realism = false;              // a realism_config was sent
  std::optional<std::uint32_t> vision_port;
  friend bool operator==(const SimulatorConfig&, const SimulatorConfig&) = default;
};

struct SimulatorCommand {
  std::optional<SimulatorControl> control;
  std::optional<SimulatorConfig> config;
  friend bool operator==(const SimulatorCommand&, const SimulatorCommand&) = default;
};

struct SimulatorResponse {
  std::vector<SimulatorError> errors;
  friend bool operator==(const SimulatorResponse&, const SimulatorResponse&) = default;
};

// ---- grSim legacy packet (port 20011) ----

struct GrsimRobotCommand {
  int id = 0;
  double kick_speed_x = 0.0;   // m/s, flat kick; 0 none
  double kick_speed_z = 0.0;   // m/s, chip
  double vel_tangent = 0.0;    // m/s, forward
  double vel_normal = 0.0;     // m/s, left
  double vel_angular = 0.0;    // rad/s
  bool spinner = false;
  bool wheels_speed = false;
  std::array<double, 4> wheels{};  // wheel1..wheel4 when wheels_speed
  friend bool operator==(const GrsimRobotCommand&, const GrsimRobotCommand&) = default;
};

struct GrsimCommands {
  double timestamp = 0.0;      // s
  bool yellow = false;
  std::vector<GrsimRobotCommand> robots;
  friend bool operator==(const GrsimCommands&, const GrsimCommands&) = default;
};

struct GrsimBallReplacement {
  std::optional<double> x, y;   // m
  std::optional<double> vx, vy; // m/s
  friend bool operator==(const GrsimBallReplacement&, const GrsimBallReplacement&) = default;
};

struct GrsimRobotReplacement {
  double x = 0.0, y = 0.0;     // m
  double dir = 0.0;            // deg
  int id = 0;
  bool yellow = false;
  std::optional<bool> turn_on;
  friend bool operator==(const GrsimRobotReplacement&, const GrsimRobotReplacement&) = default;
};

struct GrsimReplacement {
  std::optional<GrsimBallReplacement> ball;
  std::vector<GrsimRobotReplacement> robots;
  friend bool operator==(const GrsimReplacement&, const GrsimReplacement&) = default;
};

struct GrsimPacket {
  std::optional<GrsimCommands> commands;
  std::optional<GrsimReplacement> replacement;
  friend bool operator==(const GrsimPacket&, const GrsimPacket&) = default;
};

// ---- Referee (game controller) basics ----

struct RefereeTeam {
  std::string name;
  int score = 0;
  int red_cards = 0;
  int yellow_cards = 0;
  int timeouts = 0;
  std::int64_t timeout_time_us = 0;
  int goalkeeper = 0;
  friend bool operator==(const RefereeTeam&, const RefereeTeam&) = default;
};

struct Referee {
  std::uint64_t packet_timestamp_us = 0;
  int stage = 0;               // Referee.Stage value
  int command = 0;             // Referee.Command value (0 HALT, 1 STOP, 2 NORMAL_START, 3 FORCE_START, ...)
  std::uint32_t command_counter = 0;
  std::uint64_t command_timestamp_us = 0;
  RefereeTeam yellow;
  RefereeTeam blue;
  std::optional<sim::Vec2> designated_position;  // m, field frame
  std::optional<bool> blue_team_on_positive_half;
  friend bool operator==(const Referee&, const Referee&) = default;
};

}  // namespace sslrl::net
