#include "app/sim_command.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "test_util.hpp"

namespace sslrl::app {
namespace {

std::string compose_error(const SimOptions& o) {
  try {
    compose_scene(o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SimCommand, WithoutOptionsRunsTheDefaultScene) {
  const Scene s = compose_scene(SimOptions{});
  EXPECT_EQ(s.source, "<default scene>");
  ASSERT_EQ(s.robots.size(), 1u);
}

TEST(SimCommand, RobotOptionMovesTheSceneRobotAndKeepsItsCommands) {
  SimOptions o;
  o.robots = {"blue,0,2.0,0.5,0.1"};
  const Scene s = compose_scene(o);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_EQ(s.robots[0].pos, (sim::Vec2{2.0, 0.5}));
  EXPECT_DOUBLE_EQ(s.robots[0].heading, 0.1);
  EXPECT_EQ(s.robots[0].commands.size(), 1u);
}

TEST(SimCommand, RobotOptionAddsANewRobot) {
  SimOptions o;
  o.robots = {"yellow,1,4.3,0.2,3.14", "yellow,2,-1,-1,0,0.5,0"};
  const Scene s = compose_scene(o);
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[1].team, sim::Team::yellow);
  EXPECT_EQ(s.robots[2].vel, (sim::Vec2{0.5, 0.0}));
}

TEST(SimCommand, CommandOptionsReplaceTheRobotsSceneCommands) {
  SimOptions o;
  o.commands = {"blue,0,0,0.5,2,0,0,field,auto,6", "blue,0,0.5,2,0,0,1,robot"};
  const Scene s = compose_scene(o);
  ASSERT_EQ(s.robots[0].commands.size(), 2u);
  EXPECT_DOUBLE_EQ(s.robots[0].commands[0].command.velocity.x, 2.0);
  EXPECT_DOUBLE_EQ(s.robots[0].commands[0].command.kick_speed, 6.0);
  EXPECT_EQ(s.robots[0].commands[1].command.frame, sim::VelocityFrame::robot);
}

TEST(SimCommand, OptionsOverrideSceneValues) {
  SimOptions o;
  o.steps = 10;
  o.seed = 99;
  o.ball = "1,1";
  o.ball_vel = "-1,0";
  const Scene s = compose_scene(o);
  EXPECT_EQ(s.steps, 10);
  EXPECT_EQ(s.seed, 99u);
  EXPECT_EQ(s.ball_pos, (sim::Vec2{1.0, 1.0}));
  EXPECT_EQ(s.ball_vel, (sim::Vec2{-1.0, 0.0}));
}

TEST(SimCommand, FieldOptionKeepsTheFilesFieldOverrides) {
  testing::ScratchDir dir;
  const std::string path = dir.file("wide.toml");
  testing::write_file(path, "field = \"div_b\"\n[model.field]\ngoal_width = 1.2\n");
  SimOptions o;
  o.scene_path = path;
  o.field = "div_a";
  const Scene s = compose_scene(o);
  EXPECT_EQ(s.field, sim::FieldPreset::div_a);
  EXPECT_DOUBLE_EQ(s.model.field.length, sim::field_preset(sim::FieldPreset::div_a).length);
  EXPECT_DOUBLE_EQ(s.model.field.goal_width, 1.2);
}

TEST(SimCommand, ComposedSceneIsValidatedAgainstTheNewField) {
  // x = 3.5 m is inside the div_b walls (4.8 m) but beyond those of the 6.05 m thesis field.
  testing::ScratchDir dir;
  const std::string path = dir.file("far.toml");
  testing::write_file(path, "[[robot]]\nteam = \"blue\"\nid = 0\npos = [3.5, 1.0]\n");
  SimOptions o;
  o.scene_path = path;
  EXPECT_EQ(compose_error(o), "(accepted)");
  o.field = "thesis";
  const std::string e = compose_error(o);
  EXPECT_NE(e.find(path + ":1: robot[0].pos"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the field walls"), std::string::npos) << e;
  EXPECT_NE(e.find("(thesis)"), std::string::npos) << e;
}

TEST(SimCommand, OptionErrorsNameTheOption) {
  SimOptions o;
  o.ball = "9,0";
  std::string e = compose_error(o);
  EXPECT_EQ(e.rfind("--ball 9,0 (pos):", 0), 0u) << e;
  o = SimOptions{};
  o.ball_vel = "7,0";
  e = compose_error(o);
  EXPECT_EQ(e.rfind("--ball-vel 7,0 (vel):", 0), 0u) << e;
  EXPECT_NE(e.find("[0, 6.5] m/s"), std::string::npos) << e;
  o = SimOptions{};
  o.robots = {"blue,1,2.55,0,0"};
  e = compose_error(o);
  EXPECT_NE(e.find("--robot blue,1,2.55,0,0 (pos)"), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps"), std::string::npos) << e;
  o = SimOptions{};
  o.commands = {"yellow,3,0,1,0,0,0"};
  e = compose_error(o);
  EXPECT_NE(e.find("no robot yellow 3"), std::string::npos) << e;
  o = SimOptions{};
  o.commands = {"blue,0,1,1,0,0,0"};
  e = compose_error(o);
  EXPECT_NE(e.find("(until)"), std::string::npos) << e;
}

TEST(SimCommand, ParserChecksValuesBeforeAnythingRuns) {
  CLI::App app;
  SimOptions o;
  add_sim_command(app, o);
  auto parse = [&app](std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());  // CLI11 takes them last-first
    app.parse(args);
  };
  try {
    parse({"sim", "--field", "nowhere"});
    FAIL() << "accepted --field nowhere";
  } catch (const CLI::ValidationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--field"), std::string::npos) << m;
    EXPECT_NE(m.find("thesis, div_b, div_a"), std::string::npos) << m;
  }
  EXPECT_THROW(parse({"sim", "--robot", "blue,0"}), CLI::ValidationError);
  EXPECT_THROW(parse({"sim", "--steps", "0"}), CLI::ValidationError);
  EXPECT_THROW(parse({"sim", "--seed", "-3"}), CLI::ValidationError);
}

TEST(SimCommand, ParserCollectsRepeatedOptions) {
  CLI::App app;
  SimOptions o;
  add_sim_command(app, o);
  std::vector<std::string> args = {"sim",         "scene.toml",
                                   "--robot",     "blue,1,0,0,0",
                                   "--robot",     "yellow,0,1,1,0",
                                   "--command",   "blue,1,0,1,1,0,0",
                                   "--ball=-1,0", "-q"};
  std::reverse(args.begin(), args.end());
  app.parse(args);
  EXPECT_EQ(o.scene_path, "scene.toml");
  EXPECT_EQ(o.robots.size(), 2u);
  EXPECT_EQ(o.commands.size(), 1u);
  EXPECT_EQ(o.ball, "-1,0");
  EXPECT_TRUE(o.quiet);
  EXPECT_FALSE(o.steps.has_value());
}

TEST(SimCommand, JsonHasOneFramePerStepPlusTheInitialOne) {
  testing::ScratchDir dir;
  SimOptions o;
  o.json_path = dir.file("run.json");
  o.steps = 50;
  std::ostringstream out;
  ASSERT_EQ(run_sim(o, out), 0);
  const auto j = nlohmann::json::parse(testing::read_file(o.json_path));
  EXPECT_EQ(j["trajectory"].size(), 51u);
  EXPECT_EQ(j["scene"]["steps"], 50);
  EXPECT_EQ(dir.entries(), 1) << "temporary file left behind";
  EXPECT_NE(out.str().find("wrote " + o.json_path), std::string::npos);
}

TEST(SimCommand, BadSceneWritesNoJson) {
  testing::ScratchDir dir;
  const std::string scene = dir.file("bad.toml");
  testing::write_file(scene, "[[robot]]\nteam = \"blue\"\nid = 0\npos = [9.0, 0.0]\n");
  SimOptions o;
  o.scene_path = scene;
  o.json_path = dir.file("run.json");
  std::ostringstream out;
  EXPECT_THROW(run_sim(o, out), InputError);
  EXPECT_FALSE(std::filesystem::exists(o.json_path));
  EXPECT_EQ(dir.entries(), 1);  // only bad.toml
  EXPECT_EQ(out.str(), "");
}

TEST(SimCommand, PrintsEventsStateAndResult) {
  std::ostringstream out;
  ASSERT_EQ(run_sim(SimOptions{}, out), 0);
  const std::string text = out.str();
  EXPECT_NE(text.find("kick"), std::string::npos) << text;
  EXPECT_NE(text.find("final state after 120 steps"), std::string::npos) << text;
  EXPECT_NE(text.find("blue 0"), std::string::npos) << text;
  EXPECT_NE(text.find("goal by blue 0 at t="), std::string::npos) << text;

  SimOptions quiet;
  quiet.quiet = true;
  std::ostringstream q;
  ASSERT_EQ(run_sim(quiet, q), 0);
  EXPECT_EQ(q.str().find("kick"), std::string::npos) << q.str();
  EXPECT_NE(q.str().find("goal by blue 0"), std::string::npos) << q.str();
}

}  // namespace
}  // namespace sslrl::app
