// Ball physics against closed forms: friction, reflection, continuous collision.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

using testing::count;
using testing::run;

TEST(BallFriction, RolledBallStopsAfterAnalyticDistance) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  const Vec2 start{-3.0, 0.0};
  const double v0 = 2.0;
  place_ball(m, s, start, {v0, 0.0});  // rolled: no slide phase
  const double expected = v0 * v0 / (2.0 * m.ball.rolling_deceleration);
  run(m, s, Commands{}, 60 * 20);
  EXPECT_EQ(s.ball.vel, Vec2{});
  const double travelled = s.ball.pos.x - start.x;
  EXPECT_NEAR(travelled, expected, 0.01 * expected);
  EXPECT_NEAR(travelled, expected, 1e-9);  // the integration is exact, in fact
}

TEST(BallFriction, KickedBallSlidesThenRollsAsInClosedForm) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  const double v0 = 3.0;
  place_ball(m, s, {-4.0, 0.0}, {v0, 0.0}, /*sliding=*/true);
  const double vr = m.ball.slide_to_roll_ratio * v0;
  const double expected = (v0 * v0 - vr * vr) / (2.0 * m.ball.sliding_deceleration) +
                          vr * vr / (2.0 * m.ball.rolling_deceleration);
  EXPECT_NEAR(ball_stopping_distance(m.ball, s.ball), expected, 1e-12);
  run(m, s, Commands{}, 60 * 20);
  EXPECT_NEAR(s.ball.pos.x + 4.0, expected, 1e-9);
}

TEST(BallFriction, SlidePhaseEndsAtRollSpeed) {
  const BallParams p;
  BallState b;
  b.vel = {4.0, 0.0};
  b.roll_speed = p.slide_to_roll_ratio * 4.0;
  const double t_slide = (4.0 - b.roll_speed) / p.sliding_deceleration;
  const BallState after = ball_free_flight(p, b, t_slide + 0.1);
  EXPECT_NEAR(after.vel.x, b.roll_speed - 0.1 * p.rolling_deceleration, 1e-12);
}

TEST(BallWall, AngleOfReflectionFollowsRestitution) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  // 30 degrees toward the +y wall; no robots in the way.
  const Vec2 v_in{2.0 * std::cos(0.5236), 2.0 * std::sin(0.5236)};
  place_ball(m, s, {0.0, 2.5}, v_in);
  std::vector<Event> events = run(m, s, Commands{}, 120, [](const State& st) { return st.ball.vel.y < 0.0; });
  ASSERT_EQ(count(events, EventType::collision, CollisionKind::ball_wall), 1);
  ASSERT_LT(s.ball.vel.y, 0.0);
  // Friction slows the ball along its direction only; the wall keeps the tangential part and
  // a share e of the normal part, so tan(out) = e tan(in).
  const double tan_in = v_in.y / v_in.x;
  const double tan_out = -s.ball.vel.y / s.ball.vel.x;
  EXPECT_NEAR(tan_out, m.ball.wall_restitution * tan_in, 1e-6);
  EXPECT_LE(s.ball.pos.y, m.wall_max.y - m.ball.radius + 1e-9);
}

// A robot standing sideways in the path of a 6.5 m/s ball, with one physics sub-step per
// frame: 0.108 m per step, so a discrete test would jump from one side of the 0.18 m body
// to overlapping its back half. The ball must bounce back.
TEST(BallContinuousCollision, FastBallNeverTunnelsThroughRobot) {
  ModelParams p;
  p.timing.substeps = 1;
  const Model m = make_model(p);
  for (double y : {0.0, 0.05, -0.07}) {
    State s = make_state(1);
    add_robot(s, Team::blue, 0, {0.0, 0.0}, testing::kPi / 2);
    place_ball(m, s, {-1.0, y}, {6.5, 0.0}, true);
    double max_x = -10.0;
    for (int i = 0; i < 60; ++i) {
      step(m, s, Commands{});
      max_x = std::max(max_x, s.ball.pos.x);
    }
    EXPECT_LT(max_x, 0.0) << "y=" << y;
    EXPECT_LT(s.ball.vel.x, 0.0) << "y=" << y;
  }
}

// A robot driving at full speed into a 6.5 m/s ball: 10 m/s closing speed.
TEST(BallContinuousCollision, FastBallNeverTunnelsThroughMovingRobot) {
  ModelParams p;
  p.timing.substeps = 1;
  const Model m = make_model(p);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {1.0, 0.0}, testing::kPi, {-3.5, 0.0});
  place_ball(m, s, {-1.0, 0.0}, {6.5, 0.0}, true);
  Commands c;
  c.robot[0].velocity = {-3.5, 0.0};
  for (int i = 0; i < 30; ++i) {
    step(m, s, c);
    EXPECT_LT(s.ball.pos.x, s.robots[0].pos.x) << "step " << i;
  }
}

// A goal post is 0.02 m thick; at 6.5 m/s and one sub-step the ball moves 0.108 m a frame.
TEST(BallContinuousCollision, FastBallNeverTunnelsThroughPost) {
  ModelParams p;
  p.timing.substeps = 1;
  const Model m = make_model(p);
  const double post_y = 0.5 * m.field.goal_width + 0.5 * m.field.goal_wall_thickness;
  State s = make_state(1);
  // Straight at the post centre from inside the field, parallel to the goal line wall?
  // No: along +y at the side wall of the goal from below, just behind the goal line.
  const double x = 0.5 * m.field.length + 0.09;
  place_ball(m, s, {x, post_y - 0.5}, {0.0, 6.5}, true);
  double max_y = -10.0;
  for (int i = 0; i < 30; ++i) {
    step(m, s, Commands{});
    max_y = std::max(max_y, s.ball.pos.y);
  }
  EXPECT_LT(max_y, post_y);
  // And into the front of the post along -x, from the field side.
  State t = make_state(1);
  place_ball(m, t, {4.0, post_y}, {6.5, 0.0}, true);
  double max_x = -10.0;
  for (int i = 0; i < 30; ++i) {
    step(m, t, Commands{});
    max_x = std::max(max_x, t.ball.pos.x);
  }
  EXPECT_LT(max_x, 0.5 * m.field.length);
}

}  // namespace
}  // namespace sslrl::sim
