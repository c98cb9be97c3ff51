#include "app/trajectory_json.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace sslrl::app {
namespace {

TEST(TrajectoryJson, ModelHoldsEveryParameter) {
  sim::ModelParams params;
  params.ball.rolling_deceleration = 0.7;
  params.timing.substeps = 9;
  const auto j = model_to_json(params);
  for (const ModelParam& p : model_params()) {
    ASSERT_TRUE(j.contains(p.section)) << p.name();
    ASSERT_TRUE(j[p.section].contains(p.key)) << p.name();
    EXPECT_EQ(j[p.section][p.key].get<double>(), get_param(params, p)) << p.name();
    EXPECT_EQ(j[p.section][p.key].is_number_integer(), p.is_integer()) << p.name();
  }
  EXPECT_EQ(j["ball"]["rolling_deceleration"].get<double>(), 0.7);
  EXPECT_EQ(j["timing"]["substeps"].get<int>(), 9);
}

TEST(TrajectoryJson, FrameHoldsBallAndEveryRobot) {
  const sim::Model model = sim::make_model(sim::FieldPreset::div_b);
  sim::State s = sim::make_state(1, {1.0, 2.0});
  sim::add_robot(s, sim::Team::blue, 0, {-1.0, 0.5}, 0.25, {0.1, 0.2}, 0.5);
  sim::add_robot(s, sim::Team::yellow, 3, {2.0, -0.5}, -1.0);
  s.step = 12;
  const auto j = frame_to_json(s, model.timing.dt);
  EXPECT_EQ(j["step"], 12);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 12 * model.timing.dt);
  EXPECT_EQ(j["ball"]["pos"], nlohmann::ordered_json::array({1.0, 2.0}));
  ASSERT_EQ(j["robots"].size(), 2u);
  EXPECT_EQ(j["robots"][0]["pos"], nlohmann::ordered_json::array({-1.0, 0.5}));
  EXPECT_EQ(j["robots"][0]["vel"], nlohmann::ordered_json::array({0.1, 0.2}));
  EXPECT_EQ(j["robots"][0]["heading"], 0.25);
  EXPECT_EQ(j["robots"][0]["omega"], 0.5);
  EXPECT_EQ(j["robots"][1]["heading"], -1.0);
}

TEST(TrajectoryJson, EventsNameRobotsByTeamAndId) {
  sim::State s = sim::make_state(1);
  sim::add_robot(s, sim::Team::yellow, 5, {0.0, 1.0}, 0.0);
  TimedEvent kick{
      3, 0.05,
      sim::Event{.type = sim::EventType::kick, .robot = 0, .where = {0.1, 1.0}, .speed = 4.0}, 0};
  const auto k = event_to_json(s, kick);
  EXPECT_EQ(k["type"], "kick");
  EXPECT_EQ(k["step"], 3);
  EXPECT_EQ(k["robot"]["team"], "yellow");
  EXPECT_EQ(k["robot"]["id"], 5);
  EXPECT_EQ(k["speed"], 4.0);
  TimedEvent goal{
      9, 0.15,
      sim::Event{.type = sim::EventType::goal, .side = -1, .where = {4.6, 0.0}, .speed = 0.0}, -1};
  const auto g = event_to_json(s, goal);
  EXPECT_EQ(g["side"], -1);
  EXPECT_TRUE(g["last_touch"].is_null());
}

TEST(TrajectoryJson, WriterProducesOneFramePerStepPlusInitial) {
  Scene scene = default_scene();
  scene.steps = 90;
  SceneRunner runner(scene);
  std::ostringstream out;
  TrajectoryWriter writer(out, scene, runner);
  writer.frame(runner);
  while (!runner.done()) {
    runner.advance();
    writer.frame(runner);
  }
  writer.finish(runner);
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["format"], "sslrl.sim.trajectory");
  EXPECT_EQ(j["version"], kTrajectoryFormatVersion);
  ASSERT_EQ(j["trajectory"].size(), 91u);
  for (std::size_t i = 0; i < j["trajectory"].size(); ++i) EXPECT_EQ(j["trajectory"][i]["step"], i);
  EXPECT_EQ(j["robots"][0]["team"], "blue");
  EXPECT_EQ(j["robots"][0]["commands"][0]["kick"], "auto");
  EXPECT_EQ(j["events"].size(), runner.events().size());
  EXPECT_EQ(j["result"]["goal"]["scorer"]["id"], 0);
  EXPECT_EQ(j["result"]["summary"], describe_result(runner.state(), runner.first_goal()));
}

}  // namespace
}  // namespace sslrl::app
