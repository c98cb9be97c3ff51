#include "web/live_session.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sslrl::web {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

ViewerExperiment session_exp1() {
  ViewerExperiment x;
  x.name = "exp1";
  x.title = "Experiment 1";
  x.test_seed = 2015;
  x.gamma = 0.95;
  rl::MlpShape v;
  v.inputs = tasks::ShootTask::kNumBaseFeatures;
  v.hidden = {6};
  v.outputs = 1;
  x.mlp_shapes = {v};
  return x;
}

// Every frame the session published since the last call.
std::vector<json> drain(FrameHub::Client& c) {
  std::vector<json> frames;
  while (auto m = c.pop(0ms)) frames.push_back(json::parse(*m));
  return frames;
}

TEST(LiveSession, TheHandcodedShooterScoresAndTheFrameSaysSo) {
  FrameHub hub(100000);
  LiveSession live({session_exp1()}, {}, hub);
  const auto c = hub.subscribe();
  bool goal_event = false;
  std::string outcome;
  std::uint64_t ep = 0;
  for (int tick = 0; tick < 60 * 10 && outcome.empty(); ++tick) {
    live.tick();
    for (const json& f : drain(*c)) {
      ep = f["ep"];
      for (const json& e : f.value("e", json::array())) goal_event = goal_event || e["type"] == "goal";
      if (f.contains("outcome")) outcome = f["outcome"];
    }
  }
  EXPECT_EQ(outcome, "goal");
  EXPECT_TRUE(goal_event);
  EXPECT_EQ(live.status()["outcome"], "goal");
  // The last frame stays on screen for the hold, then the next episode starts by itself.
  for (int tick = 0; tick < LiveSession::kHoldFrames; ++tick) live.tick();
  const auto held = drain(*c);
  ASSERT_EQ(held.size(), static_cast<std::size_t>(LiveSession::kHoldFrames)) << "60 Hz while held";
  for (const json& f : held) {
    EXPECT_EQ(f["ep"], ep);
    EXPECT_EQ(f["outcome"], "goal");
    EXPECT_FALSE(f.contains("e")) << "the events were shown once";
  }
  live.tick();
  const auto frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames.back()["ep"], ep + 1);
  EXPECT_EQ(frames.back()["s"], 0);
}

TEST(LiveSession, OneFramePerTickAdvancingBySpeedSteps) {
  FrameHub hub(1000);
  LiveSession live({session_exp1()}, {}, hub);
  const auto c = hub.subscribe();
  drain(*c);
  live.tick();
  live.tick();
  auto frames = drain(*c);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1]["s"].get<int>() - frames[0]["s"].get<int>(), 1);
  ASSERT_EQ(live.control({{"speed", 4}}), "");
  live.tick();
  live.tick();
  frames = drain(*c);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1]["s"].get<int>() - frames[0]["s"].get<int>(), 4);
  ASSERT_EQ(live.control({{"speed", "max"}}), "");
  live.tick();
  frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(live.status()["speed"], "max");
}

TEST(LiveSession, PausedPublishesNothingAndStepAdvancesOneControlStep) {
  FrameHub hub(1000);
  LiveSession live({session_exp1()}, {}, hub);
  const auto c = hub.subscribe();
  live.tick();
  ASSERT_EQ(live.control({{"action", "pause"}}), "");
  drain(*c);
  for (int i = 0; i < 10; ++i) live.tick();
  EXPECT_TRUE(drain(*c).empty());
  const std::uint64_t before = live.frames_simulated();
  ASSERT_EQ(live.control({{"action", "step"}}), "");
  live.tick();
  live.tick();
  const auto frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(live.frames_simulated(), before + 1);
  EXPECT_FALSE(live.status()["playing"].get<bool>());
}

TEST(LiveSession, ResetRestartsTheSameEpisode) {
  FrameHub hub(1000);
  LiveSession live({session_exp1()}, {}, hub);
  const auto c = hub.subscribe();
  for (int i = 0; i < 30; ++i) live.tick();
  drain(*c);
  ASSERT_EQ(live.control({{"action", "reset"}}), "");
  auto frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  const json first = frames[0];
  EXPECT_EQ(first["s"], 0);
  ASSERT_EQ(live.control({{"action", "reset"}}), "");
  frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0]["b"], first["b"]);
  EXPECT_EQ(frames[0]["r"], first["r"]);
  EXPECT_EQ(frames[0]["ep"].get<int>(), first["ep"].get<int>() + 1);
}

TEST(LiveSession, BadControlsAreRefusedAndChangeNothing) {
  FrameHub hub;
  LiveSession live({session_exp1()}, {}, hub);
  const json before = live.status();
  EXPECT_NE(live.control({{"action", "fly"}}), "");
  EXPECT_NE(live.control({{"speed", 3}}), "");
  EXPECT_NE(live.control({{"policy", "learned"}}), "") << "no model was given";
  EXPECT_NE(live.control({{"experiment", "nope"}}), "");
  EXPECT_NE(live.control({{"action", "pause"}, {"colour", "red"}}), "");
  EXPECT_NE(live.control(json::array()), "");
  json after = live.status();
  EXPECT_EQ(after["playing"], before["playing"]);
  EXPECT_EQ(after["speed"], before["speed"]);
  EXPECT_EQ(after["policy"], before["policy"]);
}

TEST(LiveSession, PlacingTheBallMovesItAndOutsideTheFieldIsRefused) {
  FrameHub hub(1000);
  LiveSession live({session_exp1()}, {}, hub);
  const auto c = hub.subscribe();
  ASSERT_EQ(live.control({{"action", "pause"}}), "");
  drain(*c);
  EXPECT_EQ(live.place({{"what", "ball"}, {"x", -1.5}, {"y", 0.5}}), "");
  auto frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0]["b"], json({-1.5, 0.5}));
  EXPECT_NE(live.place({{"what", "ball"}, {"x", 9.0}, {"y", 0.0}}), "");
  EXPECT_NE(live.place({{"what", "ball"}, {"x", 0.0}}), "");
  EXPECT_NE(live.place({{"what", "goalpost"}, {"x", 0.0}, {"y", 0.0}}), "");
  const json robot = frames[0]["r"][0];
  // The ball cannot go onto the robot, nor the robot onto the ball.
  EXPECT_NE(live.place({{"what", "ball"}, {"x", robot[2]}, {"y", robot[3]}}), "");
  EXPECT_NE(live.place({{"what", "robot"}, {"index", 0}, {"x", -1.5}, {"y", 0.5}}), "");
  EXPECT_NE(live.place({{"what", "robot"}, {"index", 5}, {"x", 1.0}, {"y", 1.0}}), "");
  EXPECT_EQ(live.place({{"what", "robot"}, {"index", 0}, {"x", -2.0}, {"y", 0.5}, {"heading", 0.0}}), "");
  frames = drain(*c);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0]["r"][0], json({0, 0, -2.0, 0.5, 0.0}));
  // Played from the placed situation, the shooter scores from there.
  ASSERT_EQ(live.control({{"action", "play"}}), "");
  std::string outcome;
  for (int tick = 0; tick < 60 * 10 && outcome.empty(); ++tick) {
    live.tick();
    for (const json& f : drain(*c)) {
      if (f.contains("outcome")) outcome = f["outcome"];
    }
  }
  EXPECT_EQ(outcome, "goal");
}

TEST(LiveSession, ALearnedModelIsAPolicyToChoose) {
  FrameHub hub(100000);
  const ViewerExperiment x = session_exp1();
  auto mlp = std::make_shared<const rl::Mlp>(x.mlp_shapes.front(), 5);
  LiveSession live({x}, {{"learned", mlp}}, hub);
  EXPECT_EQ(live.catalog()["policies"], json({"handcoded", "random", "learned"}));
  ASSERT_EQ(live.control({{"policy", "learned"}}), "");
  EXPECT_EQ(live.status()["policy"], "learned");
  const std::uint64_t before = live.frames_simulated();
  for (int i = 0; i < 30; ++i) live.tick();
  EXPECT_EQ(live.frames_simulated(), before + 30);
}

TEST(LiveSession, CatalogDrawsTheFieldToScale) {
  FrameHub hub;
  LiveSession live({session_exp1()}, {}, hub);
  const json c = live.catalog();
  ASSERT_EQ(c["experiments"].size(), 1u);
  const json f = c["experiments"][0]["field"];
  const sim::Model m = sim::make_model(tasks::thesis_model_params());
  EXPECT_DOUBLE_EQ(f["length"].get<double>(), m.field.length);
  EXPECT_DOUBLE_EQ(f["width"].get<double>(), m.field.width);
  EXPECT_DOUBLE_EQ(f["goal_width"].get<double>(), m.field.goal_width);
  EXPECT_DOUBLE_EQ(f["wall_max"][0].get<double>(), m.wall_max.x);
  EXPECT_EQ(f["segments"].size(), static_cast<std::size_t>(m.num_segments));
  EXPECT_DOUBLE_EQ(f["robot_radius"].get<double>(), m.robot.radius);
}

}  // namespace
}  // namespace sslrl::web
