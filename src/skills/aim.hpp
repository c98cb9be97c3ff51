#pragma once
// Where to shoot and how hard to pass, from the robot's Belief and its own model of the ball:
// the choices a strong SSL team's AI makes before it kicks.

#include "perception/belief.hpp"
#include "sim/model.hpp"
#include "sim/vec2.hpp"

namespace sslrl::skills {

struct AimParams {
  double post_margin = 0.04;     // m, aim at least this far inside each post
  double reaction_time = 0.0;    // s, how late the keeper is assumed to react (0: at once)
  double enough_margin = 0.1;    // m, a gap this far beyond the keeper's reach is safe enough;
                                 // among safe aims the one nearest the goal centre is taken
  int candidates = 29;           // aim points tried across the goal mouth
  // A shooter that keeps an aim (tasks::HandcodedAgent) changes it only for one whose margin
  // (capped at enough_margin) is this much larger: with the keeper in the middle of the goal
  // its believed position wobbles by a few mm from side to side, and so would the best gap.
  double switch_margin = 0.02;   // m (ours)
};

// How far a robot can move along one axis in `time` seconds, starting at velocity `v`
// (positive: toward +), accelerating at `accel` up to `max_speed`, toward + (sign +1) or -.
double reach(double v, double time, double accel, double max_speed, int sign);

// The point on the +x goal line to shoot at from `ball` with a kick of `kick_speed`: the aim
// whose path passes farthest outside what `keeper` (its believed position and velocity; null:
// no keeper) can reach before the ball crosses its line, with the robot's acceleration and
// speed limits, `params.reaction_time` late; the goal centre without a keeper.
sim::Vec2 best_gap_target(const sim::Model& model, sim::Vec2 ball, double kick_speed,
                          const perception::RobotBelief* keeper, const AimParams& params = {});

// The keeper's margin against a shot at `target`: how far (m) the ball passes outside the
// keeper's reach where it crosses the keeper's line (negative: the keeper can get there).
double keeper_margin(const sim::Model& model, sim::Vec2 ball, double kick_speed, sim::Vec2 target,
                     const perception::RobotBelief& keeper, double reaction_time);

namespace aim_detail {
// keeper_margin() for the aims (target_x, ys[i]), i < n, into out[i], with its bits: four at a
// time with AVX2 where the CPU has it (the same IEEE operations lane by lane), the rest one by
// one. best_gap_target() scores its candidates with it.
void keeper_margins(const sim::Model& model, sim::Vec2 ball, double kick_speed, double target_x, const double* ys,
                    int n, const perception::RobotBelief& keeper, double reaction_time, double* out);
}  // namespace aim_detail

// The kick speed at which a ball kicked over `distance` arrives at `arrival_speed`, under the
// model's ball friction (a kicked ball slides, then rolls); `max_speed` if even that is too
// slow.
double pass_kick_speed(const sim::Model& model, double distance, double arrival_speed, double max_speed);

}  // namespace sslrl::skills
