#include "sim/observe.hpp"

#include <algorithm>

namespace sslrl::sim {

BallRecord delayed_ball(const State& state, int delay_frames) {
  const int d = std::clamp(delay_frames, 0, kMaxDelayFrames);
  const int index = (state.history_head + kHistoryFrames - d) % kHistoryFrames;
  return state.ball_history[index];
}

Observation observe(const Model& model, State& state, int observer) {
  Observation o;
  int delay = model.vision.latency_frames;
  if (observer >= 0 && observer < state.num_robots) delay += state.robots[observer].observation_delay;
  o.delay_frames = std::min(delay, kMaxDelayFrames);
  const BallRecord b = delayed_ball(state, o.delay_frames);
  o.ball_pos = b.pos;
  o.ball_vel = b.vel;
  const double pn = model.vision.position_noise;
  const double an = model.vision.angle_noise;
  if (pn > 0.0) {
    o.ball_pos.x += pn * state.rng.normal();
    o.ball_pos.y += pn * state.rng.normal();
  }
  o.num_robots = state.num_robots;
  for (int i = 0; i < state.num_robots; ++i) {
    const RobotState& r = state.robots[i];
    RobotObservation& ro = o.robots[i];
    ro.pos = r.pos;
    ro.heading = r.heading;
    ro.vel = r.vel;
    ro.omega = r.omega;
    if (pn > 0.0) {
      ro.pos.x += pn * state.rng.normal();
      ro.pos.y += pn * state.rng.normal();
    }
    if (an > 0.0) ro.heading = wrap_angle(ro.heading + an * state.rng.normal());
  }
  return o;
}

}  // namespace sslrl::sim
