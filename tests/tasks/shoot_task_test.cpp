#include "tasks/shoot_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "rl/td_value_iteration.hpp"
#include "sim/step.hpp"
#include "tasks/evaluation.hpp"

namespace sslrl::tasks {
namespace {

// The shipped Experiment 1 task (experiments/exp1_stationary_ball.toml), in code.
ShootTaskConfig exp1_config() {
  ShootTaskConfig c;
  c.decision_steps = 15;
  c.max_decisions = 32;
  c.speeds = {0.25, 0.75, 1.5};
  c.omegas = {-2.0, -0.6, 0.0, 0.6, 2.0};
  c.shaping_weight = 0.3;
  c.shaping_gamma = 0.97;
  return c;
}

TEST(ShootTask, ActionTableIsTheProductOfTheSetsPlusTurns) {
  const ShootTask task(exp1_config());
  EXPECT_EQ(task.num_actions(), 8 * 3 * 5 + 5);
  EXPECT_EQ(task.num_features(), static_cast<int>(task.feature_names().size()));
  EXPECT_EQ(task.num_features(), ShootTask::kNumBaseFeatures);
}

TEST(ShootTask, ResetIsAPureFunctionOfTheSeedAndInsideTheStartRegion) {
  const ShootTaskConfig c = exp1_config();
  const ShootTask task(c);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const ShootState a = task.reset(seed);
    const ShootState b = task.reset(seed);
    ASSERT_EQ(sim::state_hash(a.world), sim::state_hash(b.world));
    const sim::Vec2 ball = a.world.ball.pos;
    EXPECT_GE(ball.x, c.ball_x.lo);
    EXPECT_LE(ball.x, c.ball_x.hi);
    EXPECT_GE(ball.y, c.ball_y.lo);
    EXPECT_LE(ball.y, c.ball_y.hi);
    const double d = sim::norm(a.world.robots[0].pos - ball);
    EXPECT_GE(d, c.agent_distance.lo - 1e-12);
    EXPECT_LE(d, c.agent_distance.hi + 1e-12);
  }
  EXPECT_NE(sim::state_hash(task.reset(1).world), sim::state_hash(task.reset(2).world));
}

TEST(ShootTask, FeaturesFollowTheThesisDefinitions) {
  const ShootTask task(exp1_config());
  ShootState s = task.reset(3);
  // Agent 0.5 m straight behind the ball on the ball-target line, facing the target.
  const sim::Vec2 ball{1.0, 0.0};
  s.world.ball.pos = ball;
  s.world.robots[0].pos = {0.5, 0.0};
  s.world.robots[0].heading = 0.0;
  s.world.robots[0].vel = {};
  s.world.robots[0].omega = 0.0;
  std::vector<double> f(static_cast<std::size_t>(task.num_features()));
  task.features(s, f);
  EXPECT_NEAR(f[0], 0.5 / task.config().d_max, 1e-12);  // D
  EXPECT_NEAR(f[1], 1.0, 1e-12);                        // cos alpha
  EXPECT_NEAR(f[2], 0.0, 1e-12);                        // sin alpha
  EXPECT_NEAR(f[3], 1.0, 1e-12);                        // cos beta
  EXPECT_NEAR(f[4], 0.0, 1e-12);
  EXPECT_NEAR(f[8], -0.5 / task.config().d_max, 1e-12);  // behind the ball
  EXPECT_NEAR(f[10], 0.5 / task.config().d_max, 1e-12);  // ball straight ahead
  // Turned 90 degrees left: alpha = +90 degrees; the ball is now to the right.
  s.world.robots[0].heading = 1.5707963267948966;
  task.features(s, f);
  EXPECT_NEAR(f[2], 1.0, 1e-12);
  EXPECT_NEAR(f[11], -0.5 / task.config().d_max, 1e-12);
}

TEST(ShootTask, DrivingStraightThroughTheBallScores) {
  const ShootTask task(exp1_config());
  ShootState s = task.reset(3);
  s.world.ball.pos = {1.0, 0.0};
  s.world.robots[0].pos = {0.6, 0.0};
  s.world.robots[0].heading = 0.0;
  s.world.robots[0].vel = {};
  // Forward at 1.5 m/s without turning.
  int forward = -1;
  for (int a = 0; a < task.num_actions(); ++a) {
    const Action& act = task.actions()[static_cast<std::size_t>(a)];
    if (act.direction == 0.0 && act.speed == 1.5 && act.omega == 0.0) forward = a;
  }
  ASSERT_GE(forward, 0);
  rl::Transition t;
  for (int k = 0; k < 10 && !t.terminal; ++k) t = task.step(s, forward);
  ASSERT_TRUE(t.terminal);
  EXPECT_EQ(t.outcome, kGoal);
  EXPECT_GT(s.goal_step, 0);
}

TEST(ShootTask, DrivingSidewaysIntoTheBallIsAPush) {
  const ShootTask task(exp1_config());
  ShootState s = task.reset(3);
  s.world.ball.pos = {1.0, 0.0};
  s.world.robots[0].pos = {1.0, -0.3};
  s.world.robots[0].heading = 0.0;  // the ball is to the left, beside the body
  int left = -1;
  for (int a = 0; a < task.num_actions(); ++a) {
    const Action& act = task.actions()[static_cast<std::size_t>(a)];
    if (std::abs(act.direction - 1.5707963267948966) < 1e-9 && act.speed == 0.75 && act.omega == 0.0) left = a;
  }
  ASSERT_GE(left, 0);
  rl::Transition t;
  for (int k = 0; k < 10 && !t.terminal; ++k) t = task.step(s, left);
  EXPECT_EQ(t.outcome, kPushed);
}

TEST(ShootTask, SteppingAFinishedEpisodeChangesNothing) {
  const ShootTask task(exp1_config());
  ShootState s = task.reset(5);
  s.outcome = kMissed;
  const std::uint64_t h = sim::state_hash(s.world);
  const rl::Transition t = task.step(s, 0);
  EXPECT_TRUE(t.terminal);
  EXPECT_EQ(t.outcome, kMissed);
  EXPECT_EQ(sim::state_hash(s.world), h);
}

TEST(ShootTask, FrameObserverSeesEveryControlStepAndChangesNothing) {
  const ShootTask task(exp1_config());
  for (int policy = 0; policy < 2; ++policy) {
    ShootState a = task.reset(11);
    ShootState b = a;
    std::vector<std::uint64_t> seen_steps;
    const FrameObserver observer = [&](const sim::State& w, const sim::StepEvents&) {
      seen_steps.push_back(w.step);
    };
    for (int d = 0; d < 40 && a.outcome == kNone; ++d) {
      const std::uint64_t before = a.world.step;
      const std::size_t frames_before = seen_steps.size();
      if (policy == 0) {
        task.step(a, 3, observer);
        task.step(b, 3);
      } else {
        task.step_handcoded(a, {}, observer);
        task.step_handcoded(b);
      }
      ASSERT_EQ(seen_steps.size() - frames_before, a.world.step - before);
      for (std::size_t k = frames_before; k < seen_steps.size(); ++k) {
        EXPECT_EQ(seen_steps[k], before + (k - frames_before) + 1);
      }
      ASSERT_EQ(sim::state_hash(a.world), sim::state_hash(b.world));
    }
    EXPECT_FALSE(seen_steps.empty());
  }
}

TEST(ShootTask, ShapingTelescopesToMinusTheStartPotential) {
  // Potential-based shaping: along any episode the shaping terms sum to
  // sum_t gamma^t (gamma Phi(s_t+1) - Phi(s_t)) = -Phi(s_0) (Phi(terminal) = 0).
  ShootTaskConfig c = exp1_config();
  const ShootTask shaped(c);
  c.shaping_weight = 0.0;
  const ShootTask plain(c);
  ShootState a = shaped.reset(11);
  ShootState b = plain.reset(11);
  const double phi0 = shaped.potential(a);
  double discounted = 0.0, g = 1.0;
  for (int k = 0; k < 40; ++k) {
    const rl::Transition ta = shaped.step(a, k % shaped.num_actions());
    const rl::Transition tb = plain.step(b, k % plain.num_actions());
    ASSERT_EQ(ta.terminal, tb.terminal);
    discounted += g * (ta.reward - tb.reward);
    g *= c.shaping_gamma;
    if (ta.terminal) break;
  }
  EXPECT_NEAR(discounted, -phi0, 1e-9);
}

TEST(ShootTask, HandcodedShooterScoresOnStationaryBall) {
  const ShootTask task(exp1_config());
  rl::ThreadPool pool(1);
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 200; ++i) seeds.push_back(1000 + i);
  const auto results = run_episodes(task, seeds, [&]() -> Stepper {
    return [&task](ShootState& s) { return task.step_handcoded(s); };
  }, pool);
  const EvaluationSummary s = summarize(results);
  EXPECT_GE(s.successes, 190);
  EXPECT_GT(s.mean_time_to_goal, 0.5);
}

// The learning check of the issue: a short Experiment 1 run must beat a random policy by a
// wide margin on 100 test episodes.
TEST(ShootTaskLearning, ShortTrainingBeatsRandomPolicyByAWideMargin) {
  const ShootTask task(exp1_config());
  rl::LearnerConfig lc;
  lc.gamma = 0.97;
  lc.epsilon = {0.3, 0.02, 300};
  lc.eta = {0.3, 0.0};
  lc.backprop.minibatch = 256;
  lc.backprop.epochs = 8;
  lc.backprop.momentum = 0.9;
  lc.episodes_per_round = 20;
  lc.replay_window = 50000;
  lc.max_episodes = 400;
  lc.max_steps_per_episode = 40;
  lc.threads = 2;
  lc.test_episodes = 0;
  rl::MlpShape shape;
  shape.inputs = task.num_features();
  shape.hidden = {40};
  shape.output = rl::OutputActivation::kSigmoid;
  rl::TdValueIteration<ShootTask> learner(task, lc, rl::Mlp(shape, 7));
  learner.train();

  const auto seeds = rl::test_episode_seeds(2015, 100);
  rl::ThreadPool pool(2);
  const double gamma = lc.gamma;
  const EvaluationSummary learned = summarize(run_episodes(task, seeds, [&]() -> Stepper {
    auto policy = std::make_shared<rl::ValueGreedyPolicy<ShootTask>>(task, learner.mlp(), gamma);
    return [&task, policy](ShootState& s) { return task.step(s, (*policy)(s)); };
  }, pool));
  const EvaluationSummary random = summarize(run_episodes(task, seeds, [&]() -> Stepper {
    return [&task](ShootState& s) {
      return task.step(s, static_cast<int>(s.world.rng.below(static_cast<std::uint64_t>(task.num_actions()))));
    };
  }, pool));
  std::printf("learned %d/100, random %d/100\n", learned.successes, random.successes);
  EXPECT_GE(learned.successes, 60);
  EXPECT_GE(learned.successes, random.successes + 50);
}

TEST(ShootTaskLearning, TrainingIsIdenticalWhateverTheThreadCount) {
  const ShootTask task(exp1_config());
  auto train = [&](int threads) {
    rl::LearnerConfig lc;
    lc.gamma = 0.97;
    lc.episodes_per_round = 10;
    lc.max_episodes = 40;
    lc.max_steps_per_episode = 40;
    lc.backprop.minibatch = 64;
    lc.backprop.epochs = 2;
    lc.threads = threads;
    lc.test_episodes = 0;
    rl::MlpShape shape;
    shape.inputs = task.num_features();
    shape.hidden = {12};
    shape.output = rl::OutputActivation::kSigmoid;
    rl::TdValueIteration<ShootTask> learner(task, lc, rl::Mlp(shape, 3));
    learner.train();
    return std::make_pair(learner.samples_collected(), learner.mlp().parameters());
  };
  const auto one = train(1);
  const auto two = train(2);
  const auto three = train(3);
  EXPECT_EQ(one.first, two.first);
  EXPECT_EQ(one.second, two.second);
  EXPECT_EQ(one.second, three.second);
}

}  // namespace
}  // namespace sslrl::tasks
