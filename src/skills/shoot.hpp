#pragma once
// Shoot: the hand-coded shooter that every learned skill is compared with, written the way
// an SSL team writes it. Three phases, chosen afresh at every control step from what the
// robot sees:
//   go around  - the robot is not behind the ball: drive to a point beside the ball (never
//                through it) and then to the staging point behind it;
//   stage      - drive to the staging point on the ball-target line behind the ball and
//                turn to face the target;
//   strike     - aligned (lateral offset and heading within tolerance): drive through the
//                ball along the line with the kicker on auto-kick.
// A moving ball is handled by aiming at where the ball will be (a first-order lead).

#include "sim/commands.hpp"
#include "sim/model.hpp"
#include "sim/observe.hpp"
#include "skills/go_to_point.hpp"

namespace sslrl::skills {

struct ShootParams {
  double staging_distance = 0.12;     // m, staging point: this far behind the ball's surface
  double around_clearance = 0.28;     // m, lateral clearance when going around the ball
  double lateral_tolerance = 0.012;   // m, to strike: offset from the ball-target line
  double heading_tolerance = 0.06;    // rad, to strike: heading error
  double strike_speed = 1.2;          // m/s, approach speed through the ball
  double lateral_gain = 8.0;          // 1/s, correction toward the line while striking
  double kick_speed = 5.0;            // m/s
  double lead_time_gain = 1.0;        // share of the ball's motion over the approach time
  GoToPointParams motion{};
};

struct ShootDebug {
  int phase = 0;  // 0 go around, 1 stage, 2 strike
};

sim::RobotCommand shoot(const sim::Model& model, const sim::Observation& obs, int self,
                        sim::Vec2 target, const ShootParams& params = {},
                        ShootDebug* debug = nullptr);

}  // namespace sslrl::skills
