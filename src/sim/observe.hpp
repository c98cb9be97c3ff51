#pragma once
// The vision model: what a robot (or a vision system) sees of the world. The ball is seen
// `model.vision.latency_frames + observer delay` control steps late, out of the State's
// history; robot poses are current (an SSL tracker filters and latency-compensates robots,
// which carry their own odometry). Gaussian noise is drawn from the State's generator, so an
// observation is deterministic too.

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace sslrl::sim {

struct RobotObservation {
  Vec2 pos;                    // m, field frame
  double heading = 0.0;        // rad
  Vec2 vel;                    // m/s
  double omega = 0.0;          // rad/s
};

struct Observation {
  Vec2 ball_pos;               // m, field frame
  Vec2 ball_vel;               // m/s, field frame
  int delay_frames = 0;        // how many control steps late the ball is seen
  std::array<RobotObservation, kMaxRobots> robots{};
  int num_robots = 0;
};

// Ball as seen `delay_frames` steps late (clamped to the history kept: kMaxDelayFrames).
// Without noise; does not touch the generator.
BallRecord delayed_ball(const State& state, int delay_frames);

// Full observation for `observer` (a robot index, or -1 for a vision system with no extra
// delay), with the model's noise drawn from state.rng.
Observation observe(const Model& model, State& state, int observer);

}  // namespace sslrl::sim
