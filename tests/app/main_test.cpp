// The sslrl binary as users see it: exit codes, one-line errors, output files. Runs the
// executable built next to this test (SSLRL_BINARY) in a subprocess.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.hpp"

namespace sslrl::app {
namespace {

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Single-quoted for /bin/sh. Built with append() alone: GCC 12 -O3 reports a false
// -Wrestrict on operator+ chains of std::string here.
std::string quote(const std::string& s) {
  std::string q;
  q.push_back('\'');
  for (char c : s) {
    if (c == '\'') {
      q.append("'\\''");
    } else {
      q.push_back(c);
    }
  }
  q.push_back('\'');
  return q;
}

// Runs `sslrl ARGS` with stdout and stderr captured in files of `dir`; with a timeout, under
// timeout(1), which kills it after that many seconds (exit code 124 or more).
Result run(const testing::ScratchDir& dir, const std::vector<std::string>& args, int timeout_s = 0) {
  const std::string out = dir.file("stdout.txt");
  const std::string err = dir.file("stderr.txt");
  std::string cmd = timeout_s > 0 ? "timeout -s KILL " + std::to_string(timeout_s) + " " : std::string();
  cmd.append(quote(SSLRL_BINARY));
  for (const auto& a : args) cmd.append(" ").append(quote(a));
  cmd.append(" >").append(quote(out)).append(" 2>").append(quote(err));
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = testing::read_file(out);
  r.err = testing::read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Main, HelpExitsZeroAndListsCommands) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("sim"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bench"), std::string::npos) << r.out;
}

TEST(Main, CommandHelpExplainsOptionsWithUnits) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"sim", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* part : {"--field", "--steps", "--robot", "--command", "--json", "m/s", "rad"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part;
  }
  const Result b = run(dir, {"bench", "--help"});
  EXPECT_EQ(b.exit_code, 0);
  EXPECT_NE(b.out.find("--min-time"), std::string::npos) << b.out;
}

TEST(Main, VersionExitsZero) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("sslrl ", 0), 0u) << r.out;
}

TEST(Main, UnknownFieldPresetExitsTwoWithOneLine) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"sim", "--field", "nowhere"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  for (const char* part : {"--field", "nowhere", "thesis", "div_b", "div_a"}) {
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " missing in: " << r.err;
  }
  EXPECT_EQ(r.out, "");
}

TEST(Main, ParseErrorsExitTwoWithOneLine) {
  testing::ScratchDir dir;
  for (const std::vector<std::string>& args : {std::vector<std::string>{"sim", "--bogus"},
                                               {"sim", "--steps", "-5"},
                                               {"sim", "--robot", "blue"},
                                               {},
                                               {"fly"},
                                               {"bench", "--min-time", "0"}}) {
    const Result r = run(dir, args);
    EXPECT_EQ(r.exit_code, 2) << (args.empty() ? "(no args)" : args.back());
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("sslrl: error: ", 0), 0u) << r.err;
  }
}

TEST(Main, BadSceneExitsTwoAndWritesNoJson) {
  testing::ScratchDir dir;
  const std::string scene = dir.file("bad.toml");
  testing::write_file(scene, "[[robot]]\nteam = \"blue\"\nid = 0\npos = [9.0, 0.0]\n");
  const std::string json = dir.file("out.json");
  const Result r = run(dir, {"sim", scene, "--json", json});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(scene), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("robot[0].pos"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[-4.71, 4.71]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(json));
  EXPECT_EQ(dir.entries(), 1) << "only bad.toml should remain";
}

TEST(Main, MissingSceneFileExitsTwo) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"sim", dir.file("absent.toml")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

TEST(Main, DefaultSceneScoresAndWritesTheTrajectory) {
  testing::ScratchDir dir;
  const std::string json = dir.file("run.json");
  const Result r = run(dir, {"sim", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("goal by blue 0 at t="), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
  const auto j = nlohmann::json::parse(testing::read_file(json));
  const int steps = j["scene"]["steps"].get<int>();
  EXPECT_EQ(steps, 120);
  ASSERT_EQ(j["trajectory"].size(), static_cast<std::size_t>(steps + 1));
  EXPECT_EQ(j["trajectory"][0]["step"], 0);
  EXPECT_EQ(j["trajectory"][steps]["step"], steps);
  EXPECT_EQ(j["trajectory"][0]["ball"]["pos"], nlohmann::json::array({3.0, 0.0}));
  bool goal = false;
  for (const auto& e : j["events"]) goal = goal || e["type"] == "goal";
  EXPECT_TRUE(goal);
  EXPECT_EQ(j["result"]["goal"]["scorer"]["team"], "blue");
}

TEST(Main, ExampleSceneScores) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"sim", SSLRL_EXAMPLE_SCENE, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("goal by blue 0"), std::string::npos) << r.out;
}

TEST(Main, BenchWithInvalidFilterExitsTwo) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"bench", "--filter", "("});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

}  // namespace
}  // namespace sslrl::app

namespace sslrl::app {
namespace {

TEST(MainTrain, TrainsEvaluatesAndWritesEveryOutputFile) {
  testing::ScratchDir dir;
  const std::string run_dir = dir.file("run");
  const Result r = run(dir, {"train", "--episodes", "60", "--out", run_dir, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("learned"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("handcoded"), std::string::npos) << r.out;
  for (const char* f : {"model.sslrl", "metrics.csv", "eval.json", "weights.md", "config.toml"}) {
    EXPECT_TRUE(std::filesystem::exists(run_dir + "/" + f)) << f;
  }
  const auto eval = nlohmann::json::parse(testing::read_file(run_dir + "/eval.json"));
  // Trained in the realistic world with randomised physics; evaluated in ideal and realistic.
  EXPECT_EQ(eval.at("training").at("world").get<std::string>(), "realistic");
  EXPECT_NE(eval.at("training").at("randomized").get<std::string>().find("ball.rolling_deceleration"), std::string::npos);
  ASSERT_TRUE(eval.at("worlds").contains("ideal"));
  for (const auto& [world, w] : eval.at("worlds").items()) for (const char* who : {"learned", "handcoded"}) {
    const auto& e = w.at(who);
    EXPECT_EQ(e.at("world").get<std::string>(), world);
    EXPECT_EQ(e.at("episodes").get<int>(), 500);
    EXPECT_EQ(e.at("experiment").get<std::string>(), "exp1_stationary_ball");
    EXPECT_TRUE(e.at("failures").contains("pushed"));
    EXPECT_EQ(e.at("ci95").size(), 2u);
    const double rate = e.at("success_rate").get<double>();
    EXPECT_GE(rate, e.at("ci95")[0].get<double>());
    EXPECT_LE(rate, e.at("ci95")[1].get<double>());
  }
  EXPECT_EQ(eval.at("training").at("episodes").get<int>(), 60);
  // metrics.csv: the header and one row per evaluation (the final one at least).
  EXPECT_GE(lines(testing::read_file(run_dir + "/metrics.csv")), 2);

  // The model evaluates alone, with the same figures as train printed.
  const std::string json = dir.file("eval.json");
  const Result e = run(dir, {"eval", "--model", run_dir + "/model.sslrl", "--json", json});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto j = nlohmann::json::parse(testing::read_file(json));
  EXPECT_EQ(j.at("successes"), eval.at("worlds").at("realistic").at("learned").at("successes"));
  EXPECT_NE(e.out.find("world realistic"), std::string::npos) << e.out;
  // ... and in the other world with its figures too.
  const Result ideal = run(dir, {"eval", "--model", run_dir + "/model.sslrl", "--world", "ideal", "--json", json});
  ASSERT_EQ(ideal.exit_code, 0) << ideal.err;
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(json)).at("successes"),
            eval.at("worlds").at("ideal").at("learned").at("successes"));
  const Result bad_world = run(dir, {"eval", "--policy", "handcoded", "--world", "mars"});
  EXPECT_EQ(bad_world.exit_code, 2);
  EXPECT_NE(bad_world.err.find("grsim, ideal, realistic"), std::string::npos) << bad_world.err;
  // (Resuming is TrainResume.*'s, on a small config: tests/app/train_command_test.cpp.)
}

TEST(MainTrain, EvalOfABaselinePrintsItsRate) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"eval", "--policy", "handcoded", "--episodes", "50"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("handcoded"), std::string::npos);
  EXPECT_NE(r.out.find("/50 goals"), std::string::npos) << r.out;
}

TEST(MainTrain, CorruptedModelIsRefusedWithExitTwo) {
  testing::ScratchDir dir;
  const std::string bad = dir.file("bad.sslrl");
  testing::write_file(bad, "SSLRLMLP this is not a model");
  const Result r = run(dir, {"eval", "--model", bad});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.sslrl"), std::string::npos) << r.err;
}

TEST(MainTrain, EvalWithoutModelOrPolicyExitsTwo) {
  testing::ScratchDir dir;
  const Result r = run(dir, {"eval"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
}

TEST(MainTrain, BadExperimentFileExitsTwoAndCreatesNoRun) {
  testing::ScratchDir dir;
  const std::string cfg = dir.file("bad.toml");
  testing::write_file(cfg, "[learning]\ngamma = 2.0\n");
  const std::string run_dir = dir.file("run");
  const Result r = run(dir, {"train", cfg, "--out", run_dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("learning.gamma"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(run_dir));
}

TEST(MainServe, BadInputExitsTwoWithOneLine) {
  testing::ScratchDir dir;
  const std::string file = dir.file("plain.txt");
  testing::write_file(file, "x");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"serve", "--port", "70000"}, {"serve", "--port", "http"},
        {"serve", "--run", dir.file("missing")}, {"serve", "--records", file},
        {"serve", "--model", file}, {"serve", "--host", "256.1.1.1", "--port", "0"}}) {
    const Result r = run(dir, args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << args[2] << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.out, "") << r.out;
  }
}

TEST(MainServe, EvalRecordWritesOneFilePerEpisodeAndAnIndex) {
  testing::ScratchDir dir;
  const std::string rec = dir.file("rec");
  const Result r = run(dir, {"eval", "--policy", "handcoded", "--episodes", "4", "--threads", "1", "--record", rec});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("recorded 4 episodes"), std::string::npos) << r.out;
  const auto index = nlohmann::json::parse(testing::read_file(rec + "/index.json"));
  ASSERT_EQ(index["episodes"].size(), 4u);
  for (const auto& e : index["episodes"]) {
    EXPECT_TRUE(std::filesystem::exists(rec + "/" + e["file"].get<std::string>()));
  }
  const std::string not_a_dir = dir.file("file.txt");
  testing::write_file(not_a_dir, "x");
  const Result bad = run(dir, {"eval", "--policy", "handcoded", "--record", not_a_dir + "/sub"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--record"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace sslrl::app

namespace sslrl::app {
namespace {

TEST(MainInput, NumbersAreParsedStrictlyOnEveryCommand) {
  testing::ScratchDir dir;
  // Each option with values it must refuse: a sign on an unsigned, past 2^64, an exponent or
  // a fraction where an integer belongs, nan and inf, spaces, hex, out of range.
  struct Case {
    std::vector<std::string> command;  // the command and any options it needs
    std::string option;
    std::vector<std::string> bad;
  };
  const std::vector<std::string> seeds = {"-1", "18446744073709551616", "99999999999999999999999", "2^64",
                                          "1e3", "0x10", " 5", "5 ", "+5", "", "nan"};
  const std::vector<std::string> counts = {"-1", "0", "1e3", "2.5", "nan", "99999999999999999999999", "0x10", "ten"};
  const std::vector<std::string> numbers = {"nan", "inf", "-inf", "1e400", "-1", "x", "1,5"};
  const std::vector<Case> cases = {
      {{"train"}, "--seed", seeds},
      {{"train"}, "--episodes", counts},
      {{"train"}, "--threads", {"-1", "257", "1e2", "nan"}},
      {{"sim"}, "--seed", seeds},
      {{"sim"}, "--steps", counts},
      {{"eval", "--policy", "handcoded"}, "--episodes", counts},
      {{"eval", "--policy", "handcoded"}, "--threads", {"-1", "1e2"}},
      {{"report"}, "--episodes", counts},
      {{"report"}, "--test-episodes", counts},
      {{"report"}, "--trajectories", {"-1", "13", "1e1"}},
      {{"report"}, "--jobs", {"-1", "65", "2.0"}},
      {{"report"}, "--seeds", {"-1", "0", "101", "1.5", "three"}},
      {{"report"}, "--learners", {"sarsa", ",", "q_learning,x"}},
      {{"train"}, "--learner", {"sarsa", "", "TD_value_iteration"}},
      {{"serve"}, "--port", {"-1", "65536", "80.5", "1e3", "http"}},
      {{"sim-server"}, "--seed", seeds},
      {{"sim-server"}, "--blue", {"-1", "17", "1e1"}},
      {{"sim-server"}, "--speed", numbers},
      {{"sim-server"}, "--duration", numbers},
      {{"sim-server"}, "--control-port", {"-1", "65536", "1e3"}},
      {{"play"}, "--robot", {"-1", "16", "1.0"}},
      {{"play"}, "--latency", numbers},
      {{"replay", "x.log"}, "--speed", numbers},
      {{"bench"}, "--min-time", numbers},
  };
  for (const Case& c : cases) {
    for (const std::string& value : c.bad) {
      std::vector<std::string> args = c.command;
      args.push_back(c.option + "=" + value);
      const Result r = run(dir, args);
      EXPECT_EQ(r.exit_code, 2) << c.command[0] << " " << c.option << "=" << value << ": " << r.err;
      EXPECT_EQ(lines(r.err), 1) << r.err;
      EXPECT_NE(r.err.find(c.option), std::string::npos) << r.err;
      EXPECT_EQ(r.out, "");
    }
  }
  // The boundaries themselves are accepted (checked where the command ends at once).
  const Result top = run(dir, {"sim", "--seed", "18446744073709551615", "--steps", "1", "--quiet"});
  EXPECT_EQ(top.exit_code, 0) << top.err;
}

TEST(MainInput, InputFilesThatAreNotRegularFilesAreRefusedAtOnce) {
  testing::ScratchDir dir;
  const std::string fifo = dir.file("input.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string big = dir.file("big.toml");
  testing::write_file(big, "# " + std::string(2u << 20, 'x') + "\n");
  // A FIFO without a writer would block an ordinary open for ever: each command runs under
  // `timeout`, so a regression fails instead of hanging the suite.
  const std::vector<std::vector<std::string>> cases = {
      {"eval", "--model", "/dev/zero"},
      {"eval", "--model", fifo},
      {"eval", fifo, "--policy", "handcoded"},
      {"train", fifo, "--out", dir.file("run")},
      {"train", big, "--out", dir.file("run")},
      {"sim", fifo},
      {"sim", "/dev/zero"},
      {"serve", "--experiment", fifo, "--port", "0"},
      {"serve", "--model", "/dev/zero", "--port", "0"},
      {"play", "--skill", "/dev/zero", "--duration", "0"},
      {"replay", fifo},
      {"replay", "/dev/zero"},
  };
  for (const auto& args : cases) {
    std::string shown;
    for (const auto& a : args) shown += a + " ";
    const Result r = run(dir, args, /*timeout_s=*/20);
    EXPECT_EQ(r.exit_code, 2) << shown << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    const bool named = r.err.find("not a regular file") != std::string::npos ||
                       r.err.find("the limit is 1 MiB") != std::string::npos;
    EXPECT_TRUE(named) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("run")));
}

TEST(MainServe, HostMustBeAnAddress) {
  testing::ScratchDir dir;
  for (const std::string host : {"", "example.com", "127.0.0.1:80", "http://127.0.0.1", "256.0.0.1"}) {
    const Result r = run(dir, {"serve", "--host", host, "--port", "0"}, 20);
    EXPECT_EQ(r.exit_code, 2) << "'" << host << "': " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--host"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not an address to bind"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

}  // namespace
}  // namespace sslrl::app
