// The kicker: speed cap, the kickable area's edges, pushes, and the moving-ball effect.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

using testing::count;
using testing::run;

struct KickScene {
  Model m = make_model(FieldPreset::div_b);
  State s = make_state(3);
  Commands c;
  KickScene() { add_robot(s, Team::blue, 0, {0.0, 0.0}, 0.0); }
  // Ball centre at (u, w) in the robot frame (heading 0: u = x, w = y).
  void ball_at(double u, double w, Vec2 vel = {}) { place_ball(m, s, {u, w}, vel); }
  double plate() const { return m.robot.front_distance + m.ball.radius; }
};

TEST(Kicker, KickSpeedIsCapped) {
  KickScene k;
  k.ball_at(k.plate() + 0.005, 0.0);
  k.c.robot[0].kick = KickMode::kick_now;
  k.c.robot[0].kick_speed = 12.0;
  const StepEvents ev = step(k.m, k.s, k.c);
  ASSERT_TRUE(ev.has(EventType::kick));
  EXPECT_NEAR(norm(k.s.ball.vel), 6.5, 0.05);  // the rest of the step's friction aside
  EXPECT_LE(norm(k.s.ball.vel), 6.5);
  EXPECT_LE(ev.find(EventType::kick)->speed, 6.5);
}

TEST(Kicker, AKickEventGivesTheBallsSidewaysOffsetFromTheKicker) {
  for (const double w : {-0.03, 0.0, 0.025}) {
    KickScene k;
    k.s.robots[0].heading = 0.5;  // the offset is in the robot frame
    const Vec2 head = unit_from_angle(0.5);
    place_ball(k.m, k.s, head * (k.plate() + 0.005) + perp(head) * w, {});
    k.c.robot[0].kick = KickMode::kick_now;
    const StepEvents ev = step(k.m, k.s, k.c);
    ASSERT_TRUE(ev.has(EventType::kick)) << w;
    EXPECT_NEAR(ev.find(EventType::kick)->offset, w, 1e-9);
  }
}

TEST(Kicker, KickOfMovingRobotIsCappedToo) {
  KickScene k;
  k.s.robots[0].vel = {3.0, 0.0};
  k.c.robot[0].velocity = {3.0, 0.0};
  k.ball_at(k.plate() + 0.06, 0.0);
  k.c.robot[0].kick = KickMode::auto_kick;
  k.c.robot[0].kick_speed = 6.5;
  const std::vector<Event> events = run(k.m, k.s, k.c, 10);
  ASSERT_EQ(count(events, EventType::kick), 1);
  for (const Event& e : events) {
    if (e.type == EventType::kick) {
      EXPECT_LE(e.speed, 6.5 + 1e-12);
    }
  }
}

TEST(Kicker, RequestedSpeedIsUsed) {
  KickScene k;
  k.ball_at(k.plate() + 0.005, 0.0);
  k.c.robot[0].kick = KickMode::kick_now;
  k.c.robot[0].kick_speed = 3.0;
  const StepEvents ev = step(k.m, k.s, k.c);
  ASSERT_TRUE(ev.has(EventType::kick));
  EXPECT_DOUBLE_EQ(ev.find(EventType::kick)->speed, 3.0);
  EXPECT_GT(k.s.ball.vel.x, 2.9);
  EXPECT_NEAR(k.s.ball.vel.y, 0.0, 1e-12);
}

TEST(Kicker, KickableAreaDepthBoundary) {
  const double eps = 1e-4;
  KickScene inside;
  const double far_edge = inside.plate() + inside.m.kicker.kickable_depth;
  inside.ball_at(far_edge - eps, 0.0);
  inside.c.robot[0].kick = KickMode::kick_now;
  EXPECT_TRUE(step(inside.m, inside.s, inside.c).has(EventType::kick));

  KickScene outside;
  outside.ball_at(far_edge + eps, 0.0);
  outside.c.robot[0].kick = KickMode::kick_now;
  EXPECT_FALSE(step(outside.m, outside.s, outside.c).has(EventType::kick));
  EXPECT_EQ(outside.s.ball.vel, Vec2{});
}

TEST(Kicker, KickableAreaWidthBoundary) {
  const double eps = 1e-4;
  KickScene inside;
  const double edge = inside.m.kicker.kickable_half_width;
  inside.ball_at(inside.plate() + 0.01, edge - eps);
  inside.c.robot[0].kick = KickMode::kick_now;
  EXPECT_TRUE(step(inside.m, inside.s, inside.c).has(EventType::kick));

  KickScene outside;
  outside.ball_at(outside.plate() + 0.01, -(edge + eps));
  outside.c.robot[0].kick = KickMode::kick_now;
  EXPECT_FALSE(step(outside.m, outside.s, outside.c).has(EventType::kick));
}

TEST(Kicker, RechargeBlocksSecondKick) {
  KickScene k;
  k.ball_at(k.plate() + 0.005, 0.0);
  k.c.robot[0].kick = KickMode::auto_kick;
  k.c.robot[0].kick_speed = 1.0;
  ASSERT_TRUE(step(k.m, k.s, k.c).has(EventType::kick));
  EXPECT_GT(k.s.robots[0].kicker_recharge, 0.0);
  // Put the ball back at once: the kicker is still recharging.
  k.ball_at(k.plate() + 0.005, 0.0);
  EXPECT_FALSE(step(k.m, k.s, k.c).has(EventType::kick));
}

TEST(Kicker, RobotDrivingSidewaysIntoBallPushesIt) {
  KickScene k;
  // Ball beside the robot (its left flank), robot drives left with its kicker armed.
  k.ball_at(0.0, k.m.robot.radius + k.m.ball.radius + 0.05);
  k.c.robot[0].velocity = {0.0, 1.0};
  k.c.robot[0].kick = KickMode::auto_kick;
  const std::vector<Event> events = run(k.m, k.s, k.c, 30);
  EXPECT_EQ(count(events, EventType::kick), 0);
  ASSERT_GE(count(events, EventType::collision, CollisionKind::ball_robot), 1);
  for (const Event& e : events) {
    if (e.collision == CollisionKind::ball_robot) {
      EXPECT_EQ(e.front, 0);
    }
  }
  EXPECT_GT(k.s.ball.pos.y, k.s.robots[0].pos.y + k.m.robot.radius);
  EXPECT_GT(k.s.ball.vel.y, 0.5);  // pushed ahead of the robot
}

TEST(Kicker, PlateWithoutKickTouchesTheBall) {
  KickScene k;
  k.ball_at(k.plate() + 0.1, 0.0);
  k.c.robot[0].velocity = {1.0, 0.0};
  const std::vector<Event> events = run(k.m, k.s, k.c, 20);
  EXPECT_EQ(count(events, EventType::kick), 0);
  bool front_touch = false;
  for (const Event& e : events) front_touch |= (e.collision == CollisionKind::ball_robot && e.front == 1);
  EXPECT_TRUE(front_touch);
}

TEST(Kicker, MovingBallLeavesOffTarget) {
  KickScene k;
  // Ball crossing in front of the plate from the right at 2 m/s.
  const double vt = 2.0;
  k.ball_at(k.plate() + 0.005, -0.03, {0.0, vt});
  k.c.robot[0].kick = KickMode::kick_now;
  k.c.robot[0].kick_speed = 5.0;
  const StepEvents ev = step(k.m, k.s, k.c);
  ASSERT_TRUE(ev.has(EventType::kick));
  const double angle = std::atan2(k.s.ball.vel.y, k.s.ball.vel.x);
  EXPECT_NEAR(angle, std::atan2(k.m.kicker.tangential_share * vt, 5.0), 0.01);
}

// A robot driven onto the ball shoves it (the push-out) into another robot's kickable box:
// that kicker fires in the same sub-step, as when it looks at the ball after every push.
TEST(Kicker, FiresInTheSubStepAPushOutBringsTheBallIntoItsBox) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(3);
  place_ball(m, s, {0.0, 0.0});
  const Vec2 pushed{m.ball.radius + 0.055, 0.0};
  // Robot 0 faces where the ball will be, 11.5 cm away (inside its kickable box), and is
  // farther from where the ball is than its kicker can see.
  const double at = 0.25 * std::numbers::pi;
  const Vec2 where = pushed + unit_from_angle(at) * 0.115;
  add_robot(s, Team::yellow, 0, where, at + std::numbers::pi);
  const double reach = m.robot.front_distance + m.ball.radius + m.kicker.kickable_depth + m.kicker.kickable_half_width;
  ASSERT_GT(norm(where - s.ball.pos), reach);
  // Robot 1 overlaps the ball from behind: its push-out, after robot 0 has been looked at,
  // moves the ball 7.65 cm along +x, out through its kicker plate.
  add_robot(s, Team::blue, 0, {-0.02, 0.0}, 0.0);
  Commands c;
  c.robot[0].kick = KickMode::auto_kick;
  c.robot[0].kick_speed = 3.0;
  const StepEvents ev = step(m, s, c);
  ASSERT_TRUE(ev.has(EventType::kick));
  EXPECT_EQ(ev.find(EventType::kick)->robot, 0);
  // Kicked in the first sub-step: the recharge has run down over the other three.
  EXPECT_NEAR(s.robots[0].kicker_recharge, m.kicker.recharge_time - 3.0 * m.sub_dt, 1e-12);
}

}  // namespace
}  // namespace sslrl::sim
