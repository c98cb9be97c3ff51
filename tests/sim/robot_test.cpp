// Robot motion under limits, robot-robot collisions, walls.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

using testing::count;
using testing::kPi;
using testing::run;

TEST(RobotMotion, AccelerationIsLimitedAndPositionFollowsClosedForm) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {0.0, 0.0}, 0.0);
  Commands c;
  c.robot[0].velocity = {3.0, 0.0};
  run(m, s, c, 15);  // 0.25 s at 4 m/s^2 -> 1 m/s
  const double t = 15 * m.timing.dt;
  EXPECT_NEAR(s.robots[0].vel.x, m.robot.max_acceleration * t, 1e-12);
  EXPECT_NEAR(s.robots[0].pos.x, 0.5 * m.robot.max_acceleration * t * t, 1e-12);
}

TEST(RobotMotion, SpeedIsCapped) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {-3.0, -2.5}, 0.0);
  Commands c;
  c.robot[0].velocity = {10.0, 10.0};
  run(m, s, c, 60);
  EXPECT_NEAR(norm(s.robots[0].vel), m.robot.max_speed, 1e-9);
}

TEST(RobotMotion, AngularRateIsCapped) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {0.0, 0.0}, 0.0);
  Commands c;
  c.robot[0].omega = 100.0;
  run(m, s, c, 60);
  EXPECT_NEAR(s.robots[0].omega, m.robot.max_angular_speed, 1e-12);
}

TEST(RobotMotion, RobotFrameCommandIsRotatedByHeading) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {0.0, 0.0}, kPi / 2);
  Commands c;
  c.robot[0].velocity = {1.0, 0.0};  // forward
  c.robot[0].frame = VelocityFrame::robot;
  run(m, s, c, 60);
  EXPECT_NEAR(s.robots[0].vel.x, 0.0, 1e-9);
  EXPECT_NEAR(s.robots[0].vel.y, 1.0, 1e-9);
}

TEST(RobotCollision, HeadOnCollisionConservesMomentumWithoutOverlap) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {-0.5, 0.0}, 0.0, {2.0, 0.0});
  add_robot(s, Team::yellow, 0, {0.5, 0.02}, kPi, {-1.0, 0.0});
  Commands c;
  c.robot[0].velocity = {2.0, 0.0};
  c.robot[1].velocity = {-1.0, 0.0};
  // Momentum changes only through the (equal, opposite) commands' accelerations, so compare
  // with the commands off at contact: coast, then collide.
  Commands coast;
  coast.robot = c.robot;
  State t = s;
  // Robots keep commanding their current velocity, so no net force acts but the contact.
  std::vector<Event> events;
  for (int i = 0; i < 40; ++i) {
    coast.robot[0].velocity = t.robots[0].vel;
    coast.robot[1].velocity = t.robots[1].vel;
    const Vec2 p_before = t.robots[0].vel + t.robots[1].vel;
    const StepEvents ev = step(m, t, coast);
    events.insert(events.end(), ev.begin(), ev.end());
    const Vec2 p_after = t.robots[0].vel + t.robots[1].vel;
    EXPECT_NEAR(p_after.x, p_before.x, 1e-9) << "step " << i;
    EXPECT_NEAR(p_after.y, p_before.y, 1e-9) << "step " << i;
    EXPECT_GE(norm(t.robots[1].pos - t.robots[0].pos), 2.0 * m.robot.radius - 1e-9);
  }
  EXPECT_GE(count(events, EventType::collision, CollisionKind::robot_robot), 1);
  // Plastic collision (restitution 0): both end with the common velocity along the normal.
  EXPECT_NEAR(t.robots[0].vel.x, t.robots[1].vel.x, 0.05);
}

TEST(RobotCollision, CrowdPushingTogetherNeverOverlaps) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  for (int i = 0; i < 6; ++i) {
    add_robot(s, Team::blue, i, {-1.0 - 0.2 * i, 0.3 * (i % 3) - 0.3}, 0.0);
    add_robot(s, Team::yellow, i, {1.0 + 0.2 * i, 0.3 * (i % 3) - 0.3}, kPi);
  }
  Commands c;
  for (int i = 0; i < s.num_robots; ++i) {
    c.robot[i].velocity = {s.robots[i].pos.x < 0 ? 2.0 : -2.0, 0.0};
  }
  double worst = 0.0;
  for (int k = 0; k < 180; ++k) {
    step(m, s, c);
    for (int i = 0; i < s.num_robots; ++i) {
      for (int j = i + 1; j < s.num_robots; ++j) {
        worst = std::max(worst, 2.0 * m.robot.radius - norm(s.robots[i].pos - s.robots[j].pos));
      }
    }
  }
  // Pairwise resolution in one pass leaves at most a small residual in a dense pile.
  EXPECT_LT(worst, 0.01);
}

TEST(RobotWalls, RobotStaysInsideTheWalls) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  add_robot(s, Team::blue, 0, {4.0, 3.0}, 0.0);
  Commands c;
  c.robot[0].velocity = {0.0, 3.0};
  const std::vector<Event> events = run(m, s, c, 120);
  EXPECT_LE(s.robots[0].pos.y, m.wall_max.y - m.robot.radius + 1e-12);
  EXPECT_GE(count(events, EventType::collision, CollisionKind::robot_wall), 1);
}

TEST(RobotWalls, RobotCannotDriveThroughGoalWall) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  // Beside the +x goal, driving down onto its +y side wall from outside.
  add_robot(s, Team::blue, 0, {4.6, 1.0}, 0.0);
  Commands c;
  c.robot[0].velocity = {0.0, -1.5};
  const std::vector<Event> events = run(m, s, c, 120);
  const double wall_top = 0.5 * m.field.goal_width + m.field.goal_wall_thickness;
  EXPECT_NEAR(s.robots[0].pos.y, wall_top + m.robot.radius, 1e-6);
  EXPECT_GE(count(events, EventType::collision, CollisionKind::robot_wall), 1);
}

}  // namespace
}  // namespace sslrl::sim
