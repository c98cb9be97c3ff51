#pragma once
// sim::Model: everything about the simulated world that does not change while it runs.
// Every parameter lives in one ...Params struct with its unit and default; docs/simulator.md
// gives the source of each default. A Model is built once (make_model) and shared read-only
// by every thread; the dynamic part of the world is sim::State.

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "sim/vec2.hpp"

namespace sslrl::sim {

enum class FieldPreset { thesis, div_b, div_a };

// Names as used in configs and on the command line: "thesis", "div_b", "div_a".
std::string_view to_string(FieldPreset preset);
std::optional<FieldPreset> parse_field_preset(std::string_view name);
inline constexpr std::string_view kFieldPresetNames = "thesis, div_b, div_a";

// Field frame: metres, origin at the centre spot, +x toward the goal the blue team attacks.
struct FieldParams {
  double length = 9.0;                  // m, playing area between the goal lines
  double width = 6.0;                   // m, playing area between the touch lines
  double boundary_width = 0.3;          // m, from the touch lines to the walls
  double goal_boundary_width = 0.3;     // m, from the goal lines to the walls
  double goal_width = 1.0;              // m, inner width between the posts
  double goal_depth = 0.18;             // m, inner depth
  double goal_wall_thickness = 0.02;    // m
  double defense_area_depth = 1.0;      // m, from the goal line into the field
  double defense_area_width = 2.0;      // m, along the goal line
  double center_circle_radius = 0.5;    // m
  double penalty_mark_distance = 6.0;   // m, from the goal centre (Div B rule: 6 m)
  double line_thickness = 0.01;         // m
};
FieldParams field_preset(FieldPreset preset);

struct BallParams {
  double radius = 0.0215;               // m
  double sliding_deceleration = 3.43;   // m/s^2, mu_slide 0.35 * g
  double rolling_deceleration = 0.49;   // m/s^2
  double slide_to_roll_ratio = 5.0 / 7.0;  // rolling starts when speed falls to this share
  double wall_restitution = 0.5;        // normal speed kept off walls and goal posts
  double robot_restitution = 0.6;       // normal speed kept off a robot's body (no kick)
  double robot_tangential_damping = 0.22;  // share of tangential relative speed lost off a robot
};

struct RobotParams {
  double radius = 0.09;                 // m
  double front_distance = 0.075;        // m, centre to the flat kicker plate
  double max_speed = 3.5;               // m/s
  double max_acceleration = 4.0;        // m/s^2, applied to the velocity error vector
  double max_angular_speed = 10.0;      // rad/s
  double max_angular_acceleration = 50.0;  // rad/s^2
  double robot_restitution = 0.0;       // robot-robot, normal speed kept (0: plastic)
  double height = 0.15;                 // m, top of the body (what hides a ball from a camera)
};

struct KickerParams {
  double kickable_depth = 0.03;         // m, ball surface up to this far in front of the plate
  double kickable_half_width = 0.04;    // m, half the width of the kickable box
  double max_kick_speed = 6.5;          // m/s, rule cap on the ball speed after a kick
  double default_kick_speed = 6.0;      // m/s, used when a command gives none
  double recharge_time = 0.1;           // s, between two kicks of one robot
  double tangential_share = 1.0;        // share of the ball's tangential velocity kept
  double normal_share = 0.2;            // share of the ball's incoming normal speed reflected
  double speed_scale = 1.0;             // actual / commanded kick speed (a weak or strong kicker)
  double speed_noise = 0.0;             // m/s, standard deviation of a kick's speed, per kick
  double weak_kick_rate = 0.0;          // probability that a kick comes out weak (grSim re-kicks
  double weak_kick_factor = 0.8;        // a ball still in its kicker zone at this share of the speed)
};

// The vision system (sim/vision.hpp): cameras above the field that detect the ball and the
// robots once per control step, as ssl-vision and the league's simulators send them.
struct VisionParams {
  double position_noise = 0.0;          // m, standard deviation of x and y of a detection
  double angle_noise = 0.0;             // rad, standard deviation of a detected orientation
  double latency = 0.0;                 // s, from capture to delivery to the team's software
  int cameras = 1;                      // 1 (whole field), 2 (halves) or 4 (quadrants)
  double camera_overlap = 0.0;          // m, width of the strip two neighbouring cameras share
  double camera_height = 4.0;           // m, above the field centre of each camera's area
  double ball_miss_rate = 0.0;          // probability a camera misses the ball in a frame
  double robot_miss_rate = 0.0;         // probability a camera misses a robot in a frame
  int occlusion = 0;                    // 1: a robot between a camera and the ball hides it
  double camera_offset = 0.0;           // m, each camera's calibration error: camera c of n
                                        // reports everything shifted this far toward the angle
                                        // pi + 2 pi c / n (two cameras: -x, +x)
};

// How step() moves bodies in a control step where nothing can touch anything (see step.hpp).
enum class FreeMotion : unsigned char {
  substeps,     // sub-step by sub-step, like every other step: the world's physics
  closed_form,  // one closed-form move per control step: a planner's cheaper model of it
};

struct TimingParams {
  double dt = 1.0 / 60.0;               // s, one control step
  int substeps = 4;                     // physics sub-steps per control step
  int max_steps = 0;                    // control steps before a timeout event; 0: never
};

// Names as used in configs: "substeps", "closed_form".
std::string_view to_string(FreeMotion motion);
std::optional<FreeMotion> parse_free_motion(std::string_view name);
inline constexpr std::string_view kFreeMotionNames = "substeps, closed_form";

struct ModelParams {
  FieldParams field{};
  BallParams ball{};
  RobotParams robot{};
  KickerParams kicker{};
  VisionParams vision{};
  TimingParams timing{};
};

// A static line obstacle with thickness (a capsule): walls, goal sides and goal backs. Goal
// posts are the rounded ends of the goal side walls at the goal line.
struct Segment {
  Vec2 a;                               // m, field frame
  Vec2 b;                               // m, field frame
  double half_thickness = 0.0;          // m
  bool is_goal = false;                 // part of a goal (a post or a goal wall)
};

inline constexpr int kMaxSegments = 16;

struct Model : ModelParams {
  // How step() moves bodies that nothing is near. Not a parameter of the world: make_model()
  // gives substeps, the world's physics; a planner may set closed_form on its own model.
  FreeMotion free_motion = FreeMotion::substeps;
  // Derived at make_model(), never set by hand.
  double sub_dt = 0.0;                  // s, timing.dt / timing.substeps
  double front_half_width = 0.0;        // m, half the chord of the flat front
  // m, the farthest a ball centre can be from a robot centre and touch its body (R + r_b) or
  // be seen by its kicker's break-beam (the far corner of the kickable box)
  double ball_touch_reach = 0.0;
  Vec2 wall_min;                        // m, inner side of the boundary walls
  Vec2 wall_max;
  std::array<Segment, kMaxSegments> segments{};
  int num_segments = 0;

  std::span<const Segment> obstacles() const { return {segments.data(), std::size_t(num_segments)}; }
};

// Builds a model with derived geometry from parameters. Parameters are assumed valid; see
// validate() for the checks configs go through.
Model make_model(const ModelParams& params);
Model make_model(FieldPreset preset);

// Returns an empty string if the parameters are usable, else one line naming the first bad
// parameter and its allowed range.
std::string validate(const ModelParams& params);

// The longest vision latency a model may have.
inline constexpr double kMaxLatency = 0.5;  // s

}  // namespace sslrl::sim
