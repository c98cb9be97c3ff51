#include "app/experiment.hpp"
#include "app/scene.hpp"

#include <gtest/gtest.h>

#include <string>

#include "test_util.hpp"

namespace sslrl::app {
namespace {

std::string expect_refused(const std::string& text) {
  try {
    parse_experiment(text, "x.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

TEST(Experiment, EmbeddedDefaultIsTheShippedFile) {
  EXPECT_EQ(default_experiment_text(), testing::read_file(SSLRL_EXP1_CONFIG));
  const ExperimentConfig x = default_experiment();
  EXPECT_EQ(x.name, "exp1_stationary_ball");
  EXPECT_EQ(x.task.decision_steps, 15);
  EXPECT_DOUBLE_EQ(x.task.model.field.length, 6.05);
  EXPECT_EQ(x.mlp.hidden, std::vector<int>{40});
  EXPECT_EQ(x.mlp.inputs, tasks::ShootTask::kNumBaseFeatures);
  EXPECT_EQ(x.test_episodes, 500);
  EXPECT_EQ(x.learner.test_seed, 2015u);
  EXPECT_DOUBLE_EQ(x.task.shaping_gamma, x.learner.gamma);
  const tasks::ShootTask task(x.task);
  EXPECT_EQ(task.num_actions(), 125);
}

TEST(Experiment, EmptyFileGivesTheDefaults) {
  const ExperimentConfig x = parse_experiment("", "empty.toml");
  EXPECT_EQ(x.task.decision_steps, tasks::ShootTaskConfig{}.decision_steps);
}

TEST(Experiment, PrecisionIsFloat64UnlessTheConfigSaysFloat32) {
  EXPECT_EQ(parse_experiment("", "p.toml").learner.backprop.precision, rl::Precision::kFloat64);
  EXPECT_EQ(parse_experiment("[learning]\nprecision = \"float32\"\n", "p.toml").learner.backprop.precision,
            rl::Precision::kFloat32);
}

TEST(Experiment, ModelOverridesApply) {
  const ExperimentConfig x = parse_experiment(
      "[world]\nfield = \"div_b\"\n[world.model.ball]\nrolling_deceleration = 0.7\n", "o.toml");
  EXPECT_DOUBLE_EQ(x.task.model.field.length, 9.0);
  EXPECT_DOUBLE_EQ(x.task.model.ball.rolling_deceleration, 0.7);
}

TEST(Experiment, BadInputIsRefusedNamingFileKeyAndRange) {
  std::string e = expect_refused("[decision]\nstepz = 3\n");
  EXPECT_NE(e.find("x.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("decision.stepz"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed keys"), std::string::npos) << e;

  e = expect_refused("[decision]\nsteps = 0\n");
  EXPECT_NE(e.find("decision.steps"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 600]"), std::string::npos) << e;

  e = expect_refused("[actions]\nspeeds = [0.5, 9.0]\n");
  EXPECT_NE(e.find("actions.speeds[1]"), std::string::npos) << e;

  e = expect_refused("[learning]\ngamma = \"high\"\n");
  EXPECT_NE(e.find("learning.gamma"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;

  e = expect_refused("[learning]\ngamma = nan\n");
  EXPECT_NE(e.find("learning.gamma"), std::string::npos) << e;

  e = expect_refused("[start]\nball_x = [2.0, 0.5]\n");
  EXPECT_NE(e.find("start.ball_x"), std::string::npos) << e;

  e = expect_refused("[world]\nfield = \"div_c\"\n");
  EXPECT_NE(e.find("thesis, div_b, div_a"), std::string::npos) << e;

  e = expect_refused("[learning]\nprecision = \"float16\"\n");
  EXPECT_NE(e.find("learning.precision"), std::string::npos) << e;
  EXPECT_NE(e.find("float64, float32"), std::string::npos) << e;

  e = expect_refused("[mlp]\noutput = \"tanh\"\n");
  EXPECT_NE(e.find("sigmoid, linear"), std::string::npos) << e;

  e = expect_refused("[world.model.kicker]\nmax_kick_speed = 8.0\n");
  EXPECT_NE(e.find("world.model.kicker.max_kick_speed"), std::string::npos) << e;

  e = expect_refused("title = 3\n");
  EXPECT_NE(e.find("title"), std::string::npos) << e;

  e = expect_refused("[decision\n");
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

// [agent] free_motion chooses how the agent's model moves free bodies; the world's physics is
// never affected.
TEST(Experiment, AgentFreeMotionChoosesTheAgentsModelAndOnlyIt) {
  EXPECT_EQ(parse_experiment("", "d.toml").task.free_motion, sim::FreeMotion::closed_form);
  const ExperimentConfig x = parse_experiment("[agent]\nfree_motion = \"substeps\"\n", "s.toml");
  EXPECT_EQ(x.task.free_motion, sim::FreeMotion::substeps);
  const tasks::ShootTask closed(parse_experiment("", "d.toml").task);
  const tasks::ShootTask stepped(x.task);
  EXPECT_EQ(closed.agent_model().free_motion, sim::FreeMotion::closed_form);
  EXPECT_EQ(stepped.agent_model().free_motion, sim::FreeMotion::substeps);
  EXPECT_EQ(closed.model().free_motion, sim::FreeMotion::substeps);
  const std::string e = expect_refused("[agent]\nfree_motion = \"fast\"\n");
  EXPECT_NE(e.find("agent.free_motion"), std::string::npos) << e;
  EXPECT_NE(e.find("substeps, closed_form"), std::string::npos) << e;
}

TEST(Experiment, MissingFileIsRefused) {
  try {
    load_experiment_file("/nonexistent/exp.toml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/exp.toml"), std::string::npos);
  }
}

}  // namespace
}  // namespace sslrl::app
