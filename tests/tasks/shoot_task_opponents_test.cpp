// The shooting task with a goalkeeper, a rolling ball or a pass receiver (Experiments 2-9).
#include <gtest/gtest.h>

#include <cmath>

#include "sim/step.hpp"
#include "tasks/shoot_task.hpp"

namespace sslrl::tasks {
namespace {

constexpr double kPi = 3.14159265358979323846;

ShootTaskConfig base_config() {
  ShootTaskConfig c;
  c.decision_steps = 15;
  c.max_decisions = 32;
  c.speeds = {0.25, 0.75, 1.5};
  c.omegas = {-2.0, -0.6, 0.0, 0.6, 2.0};
  return c;
}

int forward_action(const ShootTask& task, double speed) {
  for (int a = 0; a < task.num_actions(); ++a) {
    const Action& act = task.actions()[static_cast<std::size_t>(a)];
    if (act.direction == 0.0 && act.speed == speed && act.omega == 0.0) return a;
  }
  return -1;
}

// Puts the ball still at `ball` and the agent 0.3 m behind it on the line to `aim`, facing it.
void line_up(ShootState& s, sim::Vec2 ball, sim::Vec2 aim) {
  const sim::Vec2 u = (aim - ball) / sim::norm(aim - ball);
  s.world.ball.pos = ball;
  s.world.ball.vel = {};
  s.world.ball.roll_speed = 0.0;
  s.world.robots[ShootTask::kAgent].pos = ball - u * 0.3;
  s.world.robots[ShootTask::kAgent].heading = std::atan2(u.y, u.x);
  s.world.robots[ShootTask::kAgent].vel = {};
}

rl::Transition drive_forward(const ShootTask& task, ShootState& s) {
  const int a = forward_action(task, 1.5);
  EXPECT_GE(a, 0);
  rl::Transition t;
  for (int k = 0; k < 12 && !t.terminal; ++k) t = task.step(s, a);
  return t;
}

TEST(ShootTaskOpponents, AKeeperInTheShotsPathSavesIt) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::static_spot;
  c.keeper_spot_y = {0.0, 0.0};
  const ShootTask task(c);
  ShootState s = task.reset(1);
  ASSERT_EQ(s.world.num_robots, 2);
  EXPECT_EQ(s.world.robots[ShootTask::kOther].team, sim::Team::yellow);
  EXPECT_NEAR(s.world.robots[ShootTask::kOther].pos.y, 0.0, 1e-12);
  line_up(s, {2.0, 0.0}, {3.025, 0.0});
  const rl::Transition t = drive_forward(task, s);
  EXPECT_EQ(t.outcome, kSaved);
  // The same shot at the open gap scores.
  ShootState g = task.reset(1);
  line_up(g, {2.0, 0.0}, {3.025, 0.24});
  EXPECT_EQ(drive_forward(task, g).outcome, kGoal);
}

TEST(ShootTaskOpponents, OpenSegmentTargetIsTheCentreOfTheLargerGap) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::static_spot;
  c.keeper_spot_y = {0.2, 0.2};
  c.target_mode = TargetMode::open_segment;
  const ShootTask task(c);
  const ShootState s = task.reset(4);
  // Gaps: [-0.35, 0.2 - 0.09] (0.46 m) and [0.29, 0.35]: the aim is the first's centre.
  EXPECT_NEAR(s.target.y, 0.5 * (-0.35 + 0.11), 1e-9);
  EXPECT_NEAR(s.target.x, 3.025, 1e-12);
}

TEST(ShootTaskOpponents, FarCornerIsOnTheSideAwayFromTheKeeper) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::far_corner;
  c.ball_y = {0.4, 1.2};  // the ball left of centre: the dynamic keeper leans left
  const ShootTask task(c);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const ShootState s = task.reset(seed);
    ASSERT_GT(s.world.robots[ShootTask::kOther].pos.y, 0.0);
    EXPECT_NEAR(s.target.y, -(0.35 - c.corner_margin), 1e-12);
  }
}

TEST(ShootTaskOpponents, KeeperSeesTheBallWithTheConfiguredDelay) {
  ShootTaskConfig c = base_config();
  c.keeper.kind = skills::KeeperKind::competitive;
  c.target_mode = TargetMode::far_corner;
  for (const auto& [ms, frames] : {std::pair{0, 0}, {50, 3}, {100, 6}}) {
    c.keeper_delay_ms = ms;
    const ShootTask task(c);
    EXPECT_EQ(task.reset(2).world.robots[ShootTask::kOther].observation_delay, frames);
  }
}

TEST(ShootTaskOpponents, MovingBallRollsAcrossTheLineAtRhoTimesTheStartSpeed) {
  ShootTaskConfig c = base_config();
  c.ball_speed = {1.0, 2.0};
  c.rho = 0.75;
  c.ball_direction_deg = {30.0, 150.0};
  const ShootTask task(c);
  int slowed = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const ShootState s = task.reset(seed);
    const double speed = sim::norm(s.world.ball.vel);
    EXPECT_LE(speed, 1.5 + 1e-12);
    if (speed < 0.75 - 1e-12) ++slowed;  // no direction kept it in play at the drawn speed
    // Left alone, the ball stops inside the field, 0.3 m clear of the lines.
    const sim::BallState b = s.world.ball;
    const sim::Vec2 stop = b.pos + b.vel / speed * sim::ball_stopping_distance(task.model().ball, b);
    EXPECT_LT(std::abs(stop.x), 0.5 * task.model().field.length - 0.3 + 1e-9);
    EXPECT_LT(std::abs(stop.y), 0.5 * task.model().field.width - 0.3 + 1e-9);
    EXPECT_DOUBLE_EQ(s.world.ball.roll_speed, speed);  // rolling, not sliding
    const sim::Vec2 line = s.base_target - s.world.ball.pos;
    const double angle = std::abs(sim::wrap_angle(std::atan2(s.world.ball.vel.y, s.world.ball.vel.x) -
                                                  std::atan2(line.y, line.x)));
    EXPECT_GE(angle, 30.0 * kPi / 180.0 - 1e-9);
    EXPECT_LE(angle, 150.0 * kPi / 180.0 + 1e-9);
  }
  EXPECT_LT(slowed, 5);
}

TEST(ShootTaskOpponents, LeadShiftsTheAimAgainstTheBallsSidewaysMotion) {
  ShootTaskConfig c = base_config();
  c.ball_speed = {1.0, 1.0};
  c.lead_target = true;
  c.kick_speed = 5.0;
  const ShootTask task(c);
  ShootState s = task.reset(3);
  s.world.ball.pos = {1.0, 0.0};
  s.world.ball.vel = {0.0, 1.0};
  s.world.robots[0].pos = {0.5, -0.5};
  // One decision of standing still, then the aim is recomputed from the ball's new state.
  int still = -1;
  for (int a = 0; a < task.num_actions(); ++a) {
    const Action& act = task.actions()[static_cast<std::size_t>(a)];
    if (act.speed == 0.0 && act.omega == 0.0) still = a;
  }
  ASSERT_GE(still, 0);
  task.step(s, still);
  const sim::Vec2 ball = s.world.ball.pos;
  const sim::Vec2 line = s.base_target - ball;
  const sim::Vec2 n = sim::perp(line / sim::norm(line));
  const double sideways = sim::dot(s.world.ball.vel, n);
  ASSERT_GT(sideways, 0.5);
  const sim::Vec2 want = s.base_target - n * (sideways * sim::norm(line) / 5.0);
  EXPECT_NEAR(s.target.x, want.x, 1e-12);
  EXPECT_NEAR(s.target.y, want.y, 1e-12);
  EXPECT_LT(s.target.y, s.base_target.y - 0.2);  // ball moving left: aim right of the target
}

TEST(ShootTaskOpponents, APassArrivingSlowlyIsReceivedAndAHardOneIsTooFast) {
  ShootTaskConfig c = base_config();
  c.target_mode = TargetMode::receiver;
  c.kick_speed = 2.5;
  for (const double kick : {2.5, 6.5}) {
    c.kick_speed = kick;
    const ShootTask task(c);
    ShootState s = task.reset(7);
    ASSERT_EQ(s.world.num_robots, 2);
    EXPECT_EQ(s.world.robots[ShootTask::kOther].team, sim::Team::blue);
    s.world.robots[ShootTask::kOther].pos = {1.5, 0.5};
    line_up(s, {0.0, 0.5}, {1.5, 0.5});
    s.target = s.base_target = {1.5, 0.5};
    const rl::Transition t = drive_forward(task, s);
    EXPECT_EQ(t.outcome, kick < 4.0 ? kGoal : kTooFast) << "kick " << kick;
    EXPECT_EQ(task.outcome_name(kGoal), "received");
  }
}

TEST(ShootTaskOpponents, StateVariablesFollowTheExperiment) {
  ShootTaskConfig c = base_config();
  EXPECT_EQ(ShootTask(c).num_features(), 12);
  c.ball_speed = {1.0, 2.0};
  EXPECT_EQ(ShootTask(c).num_features(), 14);
  c.lead_target = true;
  EXPECT_EQ(ShootTask(c).num_features(), 15);
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::far_corner;
  const ShootTask task(c);
  EXPECT_EQ(task.num_features(), 17);
  EXPECT_EQ(task.feature_names().back(), "keeper_vy/v_max");
}

TEST(ShootTaskOpponents, InconsistentSetUpsAreRefusedWithTheReason) {
  ShootTaskConfig c = base_config();
  c.target_mode = TargetMode::far_corner;
  EXPECT_NE(c.validate().find("needs a goalkeeper"), std::string::npos);
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.target_mode = TargetMode::open_segment;
  EXPECT_NE(c.validate().find("static"), std::string::npos);
  c = base_config();
  c.keeper.kind = skills::KeeperKind::dynamic;
  c.keeper_delay_ms = 40;  // not a whole number of 16.7 ms steps
  EXPECT_NE(c.validate().find("keeper_delay_ms"), std::string::npos);
  c.keeper_delay_ms = 150;  // beyond the history kept
  EXPECT_NE(c.validate().find("keeper_delay_ms"), std::string::npos);
  c = base_config();
  c.target_mode = TargetMode::receiver;
  c.keeper.kind = skills::KeeperKind::static_spot;
  EXPECT_NE(c.validate().find("no goalkeeper"), std::string::npos);
}

}  // namespace
}  // namespace sslrl::tasks
