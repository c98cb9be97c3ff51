#include "net/tracker.hpp"

#include <gtest/gtest.h>

#include <random>

namespace sslrl::net {
namespace {

DetectionFrame frame_at(double t, sim::Vec2 ball, sim::Vec2 robot, double heading) {
  DetectionFrame f;
  f.t_capture = t;
  f.t_sent = t;
  f.balls = {{ball, 0.0, 1.0}};
  f.robots = {{sim::Team::blue, 0, robot, heading, 1.0, 0.0}};
  return f;
}

TEST(Tracker, EstimatesConstantVelocityFromPositions) {
  Tracker tr;
  const sim::Vec2 v{1.5, -0.5};
  for (int k = 0; k <= 60; ++k) {
    const double t = k / 60.0;
    tr.update(frame_at(t, sim::Vec2{0.0, 0.0} + v * t, sim::Vec2{-1.0, 0.0} + v * (0.5 * t), 0.5 * t));
  }
  const auto obs = tr.observation(sim::Team::blue, 0, 1.0);
  ASSERT_TRUE(obs);
  EXPECT_NEAR(obs->ball_vel.x, v.x, 0.02);
  EXPECT_NEAR(obs->ball_vel.y, v.y, 0.02);
  EXPECT_NEAR(obs->robots[0].vel.x, 0.75, 0.02);
  EXPECT_NEAR(obs->robots[0].omega, 0.5, 0.02);
}

TEST(Tracker, ExtrapolationMakesUpForLatency) {
  Tracker tr;
  const sim::Vec2 v{2.0, 0.0};
  for (int k = 0; k <= 60; ++k) tr.update(frame_at(k / 60.0, v * (k / 60.0), {}, 0.0));
  // 50 ms later the ball is 0.1 m further on.
  const auto obs = tr.observation(sim::Team::blue, 0, 1.0 + 0.05);
  ASSERT_TRUE(obs);
  EXPECT_NEAR(obs->ball_pos.x, 2.1, 0.005);
}

TEST(Tracker, FiltersNoiseBelowTheMeasurementNoise) {
  Tracker tr;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int k = 0; k <= 120; ++k) {
    tr.update(frame_at(k / 60.0, {1.0 + noise(rng), -1.0 + noise(rng)}, {}, 0.0));
  }
  const auto obs = tr.observation(sim::Team::blue, 0, 2.0);
  ASSERT_TRUE(obs);
  EXPECT_NEAR(obs->ball_pos.x, 1.0, 0.002);
  EXPECT_NEAR(obs->ball_pos.y, -1.0, 0.002);
  EXPECT_LT(sim::norm(obs->ball_vel), 0.05);
}

TEST(Tracker, HeadingIsUnwrappedAcrossPi) {
  Tracker tr;
  for (int k = 0; k <= 60; ++k) {
    tr.update(frame_at(k / 60.0, {}, {}, sim::wrap_angle(3.0 + 1.0 * k / 60.0)));
  }
  const auto obs = tr.observation(sim::Team::blue, 0, 1.0);
  ASSERT_TRUE(obs);
  EXPECT_NEAR(obs->robots[0].omega, 1.0, 0.02);
  EXPECT_NEAR(obs->robots[0].heading, sim::wrap_angle(4.0), 0.01);
}

TEST(Tracker, NoObservationWithoutTheRobot) {
  Tracker tr;
  tr.update(frame_at(0.0, {}, {}, 0.0));
  EXPECT_FALSE(tr.observation(sim::Team::yellow, 0, 0.0));
  EXPECT_TRUE(tr.observation(sim::Team::blue, 0, 0.0));
}

}  // namespace
}  // namespace sslrl::net
