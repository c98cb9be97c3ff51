#include "skills/shoot.hpp"

#include <gtest/gtest.h>

#include "sim/step.hpp"

namespace sslrl::skills {
namespace {

// Plays the shooter at 60 Hz until a kick or `steps`; returns the kick event if any.
std::optional<sim::Event> play(const sim::Model& m, sim::State& s, sim::Vec2 target, int steps,
                               bool* touched_without_kick) {
  for (int i = 0; i < steps; ++i) {
    sim::Observation o = sim::observe(m, s, 0);
    sim::Commands c;
    c.robot[0] = shoot(m, o, 0, target);
    const sim::StepEvents ev = sim::step(m, s, c);
    for (const sim::Event& e : ev) {
      if (e.type == sim::EventType::kick) return e;
      if (e.collision == sim::CollisionKind::ball_robot) *touched_without_kick = true;
    }
  }
  return std::nullopt;
}

TEST(Shoot, GoesAroundTheBallAndKicksTowardTheTarget) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  // The robot starts in front of the ball (between ball and goal), facing away.
  sim::State s = sim::make_state(1);
  sim::add_robot(s, sim::Team::blue, 0, {1.8, 0.1}, 3.0);
  sim::place_ball(m, s, {1.0, 0.0});
  const sim::Vec2 target{3.025, 0.0};
  bool touched = false;
  const auto kick = play(m, s, target, 600, &touched);
  ASSERT_TRUE(kick.has_value());
  EXPECT_FALSE(touched);
  const sim::Vec2 dir = s.ball.vel / sim::norm(s.ball.vel);
  const sim::Vec2 want = (target - kick->where) / sim::norm(target - kick->where);
  EXPECT_GT(sim::dot(dir, want), std::cos(0.05));
}

TEST(Shoot, ReportsItsPhase) {
  const sim::Model m = sim::make_model(sim::FieldPreset::thesis);
  sim::State s = sim::make_state(1);
  sim::add_robot(s, sim::Team::blue, 0, {0.5, 0.0}, 0.0);
  sim::place_ball(m, s, {1.0, 0.0});
  ShootDebug dbg;
  sim::Observation o = sim::observe(m, s, 0);
  shoot(m, o, 0, {3.025, 0.0}, {}, &dbg);
  EXPECT_EQ(dbg.phase, 2);  // behind, aligned, on the line: strike
  s.robots[0].heading = 1.0;
  o = sim::observe(m, s, 0);
  shoot(m, o, 0, {3.025, 0.0}, {}, &dbg);
  EXPECT_EQ(dbg.phase, 1);  // behind but not facing the target: stage
}

}  // namespace
}  // namespace sslrl::skills
