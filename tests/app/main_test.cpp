// The sslrl binary as users see it: exit codes, one-line errors, output files. Runs the
// executable built next to this test (SSLRL_BINARY) in a subprocess.

#include <gtest/gtest.h>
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

// Runs `sslrl ARGS` with stdout and stderr captured in files of `dir`.
Result run(const testing::ScratchDir& dir, const std::vector<std::string>& args) {
  const std::string out = dir.file("stdout.txt");
  const std::string err = dir.file("stderr.txt");
  std::string cmd = quote(SSLRL_BINARY);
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
