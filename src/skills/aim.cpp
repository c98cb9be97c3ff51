#include "skills/aim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/cpu.hpp"
#include "common/lanes4.hpp"
#include "sim/step.hpp"

namespace sslrl::skills {

using sim::Vec2;

double reach(double v, double time, double accel, double max_speed, int sign) {
  if (time <= 0.0) return 0.0;
  const double s = sign >= 0 ? 1.0 : -1.0;
  const double v0 = s * v;  // speed toward the chosen side
  if (accel <= 0.0) return s * v0 * time;
  const double top = std::max(max_speed, v0);
  const double t1 = (top - v0) / accel;  // time to top speed
  if (time <= t1) return s * (v0 * time + 0.5 * accel * time * time);
  return s * (v0 * t1 + 0.5 * accel * t1 * t1 + top * (time - t1));
}

namespace {

sim::BallState kicked(const sim::Model& model, Vec2 from, Vec2 dir, double speed) {
  return sim::BallState{from, dir * speed, model.ball.slide_to_roll_ratio * speed};
}

}  // namespace

double keeper_margin(const sim::Model& model, Vec2 ball, double kick_speed, Vec2 target,
                     const perception::RobotBelief& keeper, double reaction_time) {
  const double inf = std::numeric_limits<double>::infinity();
  const Vec2 line = target - ball;
  if (line.x <= 1e-6 || keeper.pos.x <= ball.x) return inf;  // the keeper is not in the way
  // Where the path crosses the keeper's line, and when.
  const double f = std::clamp((keeper.pos.x - ball.x) / line.x, 0.0, 1.0);
  const Vec2 cross = ball + line * f;
  const double len = sim::norm(line);
  const double t = sim::ball_time_to_distance(model.ball, kicked(model, ball, line / len, kick_speed), len * f);
  if (!std::isfinite(t)) return inf;  // the ball stops before the keeper's line
  const double drift = keeper.pos.y + keeper.vel.y * std::min(t, reaction_time);
  const double moving = std::max(0.0, t - reaction_time);
  const double a = model.robot.max_acceleration;
  const double v = model.robot.max_speed;
  const double hi = drift + reach(keeper.vel.y, moving, a, v, +1);
  const double lo = drift + reach(keeper.vel.y, moving, a, v, -1);
  const double body = model.robot.radius + model.ball.radius;
  return std::max(cross.y - (hi + body), (lo - body) - cross.y);
}

namespace aim_detail {

namespace {

#if defined(__x86_64__)
using lanes4::M4;
using lanes4::splat4;
using lanes4::sqrt4;
using lanes4::V4;

// sim::time_to_cover's branches as lane masks, a > 0 (the caller takes a <= 0 apart).
__attribute__((target("avx2"))) inline V4 time_to_cover4(V4 v, double a, V4 d) {
  const V4 disc = v * v - splat4(2.0 * a) * d;
  const V4 t = (v - sqrt4(disc)) / splat4(a);
  const M4 stops = disc < splat4(0.0);
  const M4 there = d <= splat4(0.0);
  return there ? splat4(0.0) : stops ? splat4(std::numeric_limits<double>::infinity()) : t;
}

// reach(v, time, accel, max_speed, sign) for four times, accel > 0.
__attribute__((target("avx2"))) inline V4 reach4(double v, V4 time, double accel, double max_speed, int sign) {
  const double s = sign >= 0 ? 1.0 : -1.0;
  const double v0 = s * v;
  const double top = std::max(max_speed, v0);
  const double t1 = (top - v0) / accel;
  const V4 speeding = splat4(s) * (splat4(v0) * time + splat4(0.5 * accel) * time * time);
  const V4 cruising = splat4(s) * (splat4(v0 * t1 + 0.5 * accel * t1 * t1) + splat4(top) * (time - splat4(t1)));
  return time <= splat4(0.0) ? splat4(0.0) : time <= splat4(t1) ? speeding : cruising;
}

// keeper_margin() for the aims (target_x, ys[i]), four at a time: its expressions and
// branches lane by lane, in the same order. Returns how many it did (a multiple of four).
__attribute__((target("avx2"))) int keeper_margins_avx2(const sim::Model& model, Vec2 ball, double kick_speed,
                                                        double target_x, const double* ys, int n,
                                                        const perception::RobotBelief& keeper,
                                                        double reaction_time, double* out) {
  const double lx = target_x - ball.x;
  const double f = std::clamp((keeper.pos.x - ball.x) / lx, 0.0, 1.0);
  const sim::BallParams& bp = model.ball;
  const double roll_speed = bp.slide_to_roll_ratio * kick_speed;
  const double a = model.robot.max_acceleration;
  const double vmax = model.robot.max_speed;
  const double body = model.robot.radius + model.ball.radius;
  const V4 inf = splat4(std::numeric_limits<double>::infinity());
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const V4 ly = V4{ys[i], ys[i + 1], ys[i + 2], ys[i + 3]} - splat4(ball.y);
    const V4 cross_y = splat4(ball.y) + ly * splat4(f);
    const V4 len = sqrt4(splat4(lx * lx) + ly * ly);
    // kicked(): the ball's velocity along the line, then ball_time_to_distance() over len f.
    const V4 vx = splat4(lx) / len * splat4(kick_speed);
    const V4 vy = ly / len * splat4(kick_speed);
    const V4 left = len * splat4(f);
    const V4 speed = sqrt4(vx * vx + vy * vy);
    const V4 roll = splat4(roll_speed) < speed ? splat4(roll_speed) : speed;
    // The sliding phase first, if any (rolling_deceleration > 0: see keeper_margins()).
    const double rd = bp.rolling_deceleration;
    V4 t = splat4(0.0) + time_to_cover4(roll, rd, left);
    if (bp.sliding_deceleration > 0.0) {
      const double sd = bp.sliding_deceleration;
      const V4 d_slide = (speed * speed - roll * roll) / splat4(2.0 * sd);
      const V4 sliding_only = time_to_cover4(speed, sd, left);
      const V4 then_rolling = (speed - roll) / splat4(sd) + time_to_cover4(roll, rd, left - d_slide);
      t = speed > roll ? (left <= d_slide ? sliding_only : then_rolling) : t;
    }
    const M4 finite = (t - t) == splat4(0.0);
    const V4 rt = splat4(reaction_time);
    const V4 drift = splat4(keeper.pos.y) + splat4(keeper.vel.y) * (rt < t ? rt : t);
    const V4 late = t - rt;
    const V4 moving = splat4(0.0) < late ? late : splat4(0.0);
    const V4 hi = drift + reach4(keeper.vel.y, moving, a, vmax, +1);
    const V4 lo = drift + reach4(keeper.vel.y, moving, a, vmax, -1);
    const V4 above = cross_y - (hi + splat4(body));
    const V4 below = (lo - splat4(body)) - cross_y;
    const V4 m = finite ? (above < below ? below : above) : inf;
    for (int k = 0; k < 4; ++k) out[i + k] = m[k];
  }
  return i;
}
#endif

}  // namespace

void keeper_margins(const sim::Model& model, Vec2 ball, double kick_speed, double target_x, const double* ys, int n,
                    const perception::RobotBelief& keeper, double reaction_time, double* out) {
  int done = 0;
#if defined(__x86_64__)
  // The vector path covers what keeper_margin() works out in full (the keeper ahead of the ball
  // on the line) with a positive rolling deceleration and acceleration limit; other cases take
  // the scalar code.
  const bool plain = target_x - ball.x > 1e-6 && keeper.pos.x > ball.x && model.ball.rolling_deceleration > 0.0 &&
                     model.robot.max_acceleration > 0.0;
  if (plain && cpu_has_avx2()) {
    done = keeper_margins_avx2(model, ball, kick_speed, target_x, ys, n, keeper, reaction_time, out);
  }
#endif
  for (int i = done; i < n; ++i) {
    out[i] = keeper_margin(model, ball, kick_speed, {target_x, ys[i]}, keeper, reaction_time);
  }
}

}  // namespace aim_detail

Vec2 best_gap_target(const sim::Model& model, Vec2 ball, double kick_speed,
                     const perception::RobotBelief* keeper, const AimParams& p) {
  const double goal_x = 0.5 * model.field.length;
  const double half = std::max(0.0, 0.5 * model.field.goal_width - p.post_margin);
  if (!keeper || p.candidates < 2) return {goal_x, 0.0};
  // Every candidate's margin at once (four at a time where the CPU can), then the first best.
  constexpr int kBatch = 64;
  double ys[kBatch];
  double margins[kBatch];
  Vec2 best{goal_x, 0.0};
  double best_score = -std::numeric_limits<double>::infinity();
  for (int from = 0; from < p.candidates; from += kBatch) {
    const int n = std::min(kBatch, p.candidates - from);
    for (int k = 0; k < n; ++k) ys[k] = -half + 2.0 * half * (from + k) / (p.candidates - 1);
    aim_detail::keeper_margins(model, ball, kick_speed, goal_x, ys, n, *keeper, p.reaction_time, margins);
    for (int k = 0; k < n; ++k) {
      // Safe aims score alike; between them the more central (more room for error) wins.
      const double score = std::min(margins[k], p.enough_margin) - 1e-3 * std::abs(ys[k]);
      if (score > best_score) {
        best_score = score;
        best = {goal_x, ys[k]};
      }
    }
  }
  return best;
}

namespace {

double pass_kick_speed_bisected(const sim::Model& model, double distance, double arrival_speed, double max_speed) {
  auto arrival = [&](double v0) {
    return sim::ball_speed_at_distance(model.ball, kicked(model, {}, {1.0, 0.0}, v0), distance);
  };
  if (arrival(max_speed) <= arrival_speed) return max_speed;
  double lo = 0.0, hi = max_speed;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (arrival(mid) < arrival_speed ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

double pass_kick_speed(const sim::Model& model, double distance, double arrival_speed, double max_speed) {
  // A look-ahead asks this for each of its clones, mostly with the same inputs (the ball lies
  // still until the kick, the receiver stands): each thread keeps its last answer with the
  // inputs it depends on, and gives it again for the same bits (pass_kick_speed_bisected() is
  // a function of these alone).
  struct Last {
    double distance, arrival_speed, max_speed, sliding, rolling, ratio, speed;
    bool known = false;
  };
  thread_local Last last;
  const sim::BallParams& bp = model.ball;
  using sim::same_bits;
  if (last.known && same_bits(last.distance, distance) && same_bits(last.arrival_speed, arrival_speed) &&
      same_bits(last.max_speed, max_speed) && same_bits(last.sliding, bp.sliding_deceleration) &&
      same_bits(last.rolling, bp.rolling_deceleration) && same_bits(last.ratio, bp.slide_to_roll_ratio)) {
    return last.speed;
  }
  const double speed = pass_kick_speed_bisected(model, distance, arrival_speed, max_speed);
  last = {distance, arrival_speed, max_speed, bp.sliding_deceleration, bp.rolling_deceleration,
          bp.slide_to_roll_ratio, speed, true};
  return speed;
}

}  // namespace sslrl::skills
