#include "sim/observe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_test_util.hpp"

namespace sslrl::sim {
namespace {

TEST(Observe, DelayedObserverSeesTheBallExactlyThatManyStepsLate) {
  const Model m = make_model(FieldPreset::div_b);
  State s = make_state(1);
  const int keeper = add_robot(s, Team::yellow, 0, {4.3, 0.0}, 3.14159);
  s.robots[keeper].observation_delay = 3;
  place_ball(m, s, {0.0, 0.0}, {2.0, 0.0});
  std::vector<Vec2> truth{s.ball.pos};
  for (int i = 0; i < 10; ++i) {
    step(m, s, Commands{});
    truth.push_back(s.ball.pos);
  }
  const Observation o = observe(m, s, keeper);
  EXPECT_EQ(o.delay_frames, 3);
  EXPECT_EQ(o.ball_pos, truth[truth.size() - 1 - 3]);
  const Observation now = observe(m, s, -1);
  EXPECT_EQ(now.ball_pos, truth.back());
}

TEST(Observe, LatencyAddsToObserverDelay) {
  ModelParams p;
  p.vision.latency_frames = 2;
  const Model m = make_model(p);
  State s = make_state(1);
  const int r = add_robot(s, Team::blue, 0, {0, 0}, 0);
  s.robots[r].observation_delay = 4;
  EXPECT_EQ(observe(m, s, r).delay_frames, 6);
  EXPECT_EQ(observe(m, s, -1).delay_frames, 2);
}

TEST(Observe, NoiseHasTheConfiguredSpread) {
  ModelParams p;
  p.vision.position_noise = 0.003;
  const Model m = make_model(p);
  State s = make_state(5);
  double sum = 0, sum_sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = observe(m, s, -1).ball_pos.x;
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.0001);
  EXPECT_NEAR(sd, 0.003, 0.0001);
}

TEST(Observe, NoiseIsDeterministicPerSeed) {
  ModelParams p;
  p.vision.position_noise = 0.01;
  const Model m = make_model(p);
  State a = make_state(9);
  State b = make_state(9);
  EXPECT_EQ(observe(m, a, -1).ball_pos, observe(m, b, -1).ball_pos);
}

}  // namespace
}  // namespace sslrl::sim
