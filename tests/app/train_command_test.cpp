// `sslrl train` and `sslrl report` as a user with bad luck meets them: killed at any moment,
// stopped with Ctrl-C, resumed twice, handed a hand-edited checkpoint. Runs the binary
// (SSLRL_BINARY) in subprocesses.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <algorithm>
#include <string>
#include <thread>
#include <vector>

#include "rl/model_file.hpp"
#include "test_util.hpp"

namespace sslrl::app {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Child;
using testing::ScratchDir;

// Experiment 1 with evaluations (and so checkpoints) every 50 episodes on 10 test episodes,
// and a final evaluation on 20: a 300-episode run takes a few seconds, with six checkpoints.
std::string small_config(const ScratchDir& dir) {
  std::string text = testing::read_file(SSLRL_EXP1_CONFIG);
  const auto set = [&](const std::string& key, const std::string& value) {
    const std::size_t at = text.find("\n" + key + " = ");
    EXPECT_NE(at, std::string::npos) << key;
    const std::size_t end = text.find('\n', at + 1);
    text.replace(at + 1, end - at - 1, key + " = " + value);
  };
  set("every", "50");
  set("during_training", "10");
  set("test_episodes", "20");
  const std::string path = dir.file("small.toml");
  testing::write_file(path, text);
  return path;
}

std::vector<std::string> train_args(const std::string& config, const std::string& out, int episodes,
                                    bool resume) {
  std::vector<std::string> a = {SSLRL_BINARY, "train", config, "--out", out, "--episodes", std::to_string(episodes),
                                "--no-baseline", "--quiet"};
  if (resume) a.push_back("--resume");
  return a;
}

struct Finished {
  int exit_code = -1;
  std::string out, err;
};
Finished run_to_end(const ScratchDir& dir, const std::vector<std::string>& args) {
  Child c(args, dir.file("out.txt"), dir.file("err.txt"));
  Finished r;
  r.exit_code = c.exit_code();
  r.out = testing::read_file(dir.file("out.txt"));
  r.err = testing::read_file(dir.file("err.txt"));
  return r;
}

// Waits until the checkpoint at `model` has at least `episodes` training episodes, or the
// process ends; true in the first case.
bool wait_for_checkpoint(Child& c, const std::string& model, std::int64_t episodes) {
  const auto give_up = std::chrono::steady_clock::now() + 300s;
  while (std::chrono::steady_clock::now() < give_up) {
    if (testing::checkpoint_episodes(model) >= episodes) return true;
    if (c.finished()) return false;
    std::this_thread::sleep_for(2ms);
  }
  return false;
}

// What decides the future of a run: the network, the learner state, the metrics rows without
// their wall-clock column.
struct Outcome {
  std::uint64_t hash = 0;
  std::int64_t episodes = 0;
  std::vector<std::string> metrics;  // rows with the seconds field blanked
  nlohmann::json learned;            // eval.json's results in every world
};
Outcome outcome_of(const std::string& run_dir) {
  Outcome o;
  const rl::LoadedModel m = rl::load_model(run_dir + "/model.sslrl");
  o.hash = rl::model_hash(m.mlp, m.info.training_state);
  o.episodes = m.info.episodes;
  std::istringstream csv(testing::read_file(run_dir + "/metrics.csv"));
  std::string line;
  while (std::getline(csv, line)) {
    const std::size_t a = line.find(',');
    const std::size_t b = line.find(',', a + 1);
    const std::size_t c = line.find(',', b + 1);
    o.metrics.push_back(line.substr(0, b + 1) + "_" + line.substr(c));
  }
  o.learned = nlohmann::json::parse(testing::read_file(run_dir + "/eval.json")).at("worlds");
  return o;
}

std::vector<std::string> temp_files(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp.") != std::string::npos) names.push_back(n);
  }
  return names;
}

TEST(TrainResume, KilledAtAnyPointAndResumedIsBitIdenticalToAnUninterruptedRun) {
  ScratchDir dir;
  const std::string config = small_config(dir);
  constexpr int kEpisodes = 300;
  const std::string straight = dir.file("straight");
  const Finished s = run_to_end(dir, train_args(config, straight, kEpisodes, false));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const Outcome want = outcome_of(straight);
  ASSERT_EQ(want.episodes, kEpisodes);
  ASSERT_EQ(want.metrics.size(), 1u + kEpisodes / 50);

  // Kill points: just after a checkpoint appears, a little later (inside a round, or inside
  // the next checkpoint's write), by SIGKILL, SIGINT and SIGTERM.
  struct Point {
    std::int64_t after;     // wait for a checkpoint of at least this many episodes
    std::chrono::milliseconds delay;
    int signal;
  };
  const std::vector<std::vector<Point>> chains = {
      {{50, 0ms, SIGKILL}, {150, 7ms, SIGKILL}, {200, 31ms, SIGKILL}},
      {{100, 3ms, SIGINT}, {200, 0ms, SIGKILL}, {250, 13ms, SIGTERM}},
  };
  int chain_index = 0;
  for (const auto& chain : chains) {
    const std::string run_dir = dir.file("chain" + std::to_string(chain_index++));
    const std::string model = run_dir + "/model.sslrl";
    int kills = 0;
    bool resume = false;
    for (const Point& p : chain) {
      Child c(train_args(config, run_dir, kEpisodes, resume), dir.file("out.txt"), dir.file("err.txt"));
      if (!wait_for_checkpoint(c, model, p.after)) break;  // finished first: nothing to kill
      std::this_thread::sleep_for(p.delay);
      c.signal(p.signal);
      const int code = c.exit_code();
      if (p.signal == SIGKILL) {
        EXPECT_TRUE(code == -SIGKILL || code == 0) << code;
      } else {
        EXPECT_TRUE(code == 128 + p.signal || code == 0) << code << " " << testing::read_file(dir.file("err.txt"));
      }
      if (code == 0) break;
      ++kills;
      resume = true;
      // Whatever the moment, what is on disk is a whole checkpoint.
      EXPECT_GE(testing::checkpoint_episodes(model), p.after);
    }
    EXPECT_GE(kills, 2) << "the run ended before it could be interrupted twice";
    if (resume) {
      const Finished r = run_to_end(dir, train_args(config, run_dir, kEpisodes, true));
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const Outcome got = outcome_of(run_dir);
    EXPECT_EQ(got.hash, want.hash) << run_dir;
    EXPECT_EQ(got.metrics, want.metrics) << run_dir;
    EXPECT_EQ(got.learned, want.learned) << run_dir;
    EXPECT_EQ(temp_files(run_dir), std::vector<std::string>{}) << "a killed run's temporary files are removed";
  }
}

TEST(TrainResume, CtrlCFinishesTheRoundSavesAndSaysHowToResume) {
  ScratchDir dir;
  const std::string config = small_config(dir);
  const std::string run_dir = dir.file("run");
  const std::string model = run_dir + "/model.sslrl";
  for (const int sig : {SIGINT, SIGTERM}) {
    fs::remove_all(run_dir);
    Child c(train_args(config, run_dir, 100000, false), dir.file("out.txt"), dir.file("err.txt"));
    ASSERT_TRUE(wait_for_checkpoint(c, model, 50));
    c.signal(sig);
    EXPECT_EQ(c.exit_code(), 128 + sig);
    const std::string err = testing::read_file(dir.file("err.txt"));
    const std::int64_t saved = testing::checkpoint_episodes(model);
    EXPECT_GE(saved, 50);
    EXPECT_EQ(saved % 20, 0) << "a whole round (episodes_per_round 20)";
    EXPECT_NE(err.find("interrupted by " + std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " after episode " +
                       std::to_string(saved) + " of 100000"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("continue with: sslrl train " + config + " --out " + run_dir + " --episodes 100000 --resume"),
              std::string::npos)
        << err;
    // metrics.csv holds exactly the checkpoint's rows.
    const rl::LoadedModel m = rl::load_model(model);
    const std::string csv = testing::read_file(run_dir + "/metrics.csv");
    std::string want = csv.substr(0, csv.find('\n') + 1);
    for (const auto& row : m.info.extra.at("run").at("metrics")) want += row.get<std::string>() + "\n";
    EXPECT_EQ(csv, want);
  }
  // A second Ctrl-C ends it at once; the last checkpoint stays whole.
  fs::remove_all(run_dir);
  Child c(train_args(config, run_dir, 100000, false), dir.file("out.txt"), dir.file("err.txt"));
  ASSERT_TRUE(wait_for_checkpoint(c, model, 50));
  c.signal(SIGINT);
  // Two signals sent at once may merge into one: the second goes after the first was taken.
  const auto give_up = std::chrono::steady_clock::now() + 60s;
  while (testing::read_file(dir.file("err.txt")).find("stopping after the current") == std::string::npos &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(1ms);
  }
  const bool still_running = !c.finished();  // it had a round (~0.1 s) to finish and exit
  c.signal(SIGINT);
  EXPECT_EQ(c.exit_code(), 130);
  EXPECT_GE(testing::checkpoint_episodes(model), 50);
  if (still_running) {
    EXPECT_NE(testing::read_file(dir.file("err.txt")).find("stopping at once"), std::string::npos)
        << testing::read_file(dir.file("err.txt"));
  }
  const Finished resumed = run_to_end(dir, train_args(config, run_dir, 400, true));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
}

TEST(TrainResume, ReportStopsOnCtrlCAndTheSameCommandContinues) {
  ScratchDir dir;
  const std::string out = dir.file("report");
  const std::vector<std::string> args = {SSLRL_BINARY, "report", "--experiments", "exp1", "--out", out,
                                         "--learners", "td_value_iteration", "--episodes", "20000",
                                         "--test-episodes", "20", "--no-figures", "--trajectories", "0"};
  const std::string model = out + "/runs/exp1_stationary_ball/td_value_iteration/seed-1/model.sslrl";
  {
    Child c(args, dir.file("out.txt"), dir.file("err.txt"));
    ASSERT_TRUE(wait_for_checkpoint(c, model, 500));
    c.signal(SIGINT);
    EXPECT_EQ(c.exit_code(), 130);
    const std::string err = testing::read_file(dir.file("err.txt"));
    EXPECT_NE(err.find("report interrupted by SIGINT"), std::string::npos) << err;
    EXPECT_NE(err.find("run the same command again"), std::string::npos) << err;
  }
  const std::int64_t saved = testing::checkpoint_episodes(model);
  ASSERT_GE(saved, 500);
  // The same command resumes from the checkpoint; stopped again as soon as it says so (20000
  // episodes take long), it saves where it got to, never behind the checkpoint it resumed.
  Child c(args, dir.file("out.txt"), dir.file("err.txt"));
  const auto give_up = std::chrono::steady_clock::now() + 300s;
  while (testing::read_file(dir.file("out.txt")).find("resuming from the checkpoint") == std::string::npos &&
         !c.finished() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_NE(testing::read_file(dir.file("out.txt")).find("resuming from the checkpoint"), std::string::npos)
      << testing::read_file(dir.file("out.txt")) << testing::read_file(dir.file("err.txt"));
  c.signal(SIGINT);
  EXPECT_EQ(c.exit_code(), 130);
  EXPECT_GE(testing::checkpoint_episodes(model), saved);
  EXPECT_EQ(testing::checkpoint_episodes(model) % 20, 0) << "a whole round (episodes_per_round 20)";
  const std::string log = testing::read_file(dir.file("err.txt"));
  EXPECT_NE(log.find("report interrupted by SIGINT"), std::string::npos) << log;
  EXPECT_EQ(log.find("error"), std::string::npos) << log;
}

TEST(TrainResume, MetricsAreRewrittenFromTheCheckpoint) {
  ScratchDir dir;
  const std::string config = small_config(dir);
  const std::string run_dir = dir.file("run");
  ASSERT_EQ(run_to_end(dir, train_args(config, run_dir, 100, false)).exit_code, 0);
  const std::string metrics = run_dir + "/metrics.csv";
  const std::string good = testing::read_file(metrics);
  // A row cut mid-line (a full disk) and a row the checkpoint never saw (a kill between the
  // two): a resume must neither glue the next row onto the first nor keep the second.
  testing::write_file(metrics, good + "160,1200,3.1,10,9,0.9\n" + "200,14");
  const Finished r = run_to_end(dir, train_args(config, run_dir, 200, true));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string after = testing::read_file(metrics);
  EXPECT_EQ(after.rfind(good, 0), 0u) << after;
  std::set<std::string> episodes;
  std::istringstream lines(after);
  std::size_t columns = 0;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t n = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (columns == 0) columns = n;
    EXPECT_EQ(n, columns) << line;
    EXPECT_TRUE(episodes.insert(line.substr(0, line.find(','))).second) << "duplicate row: " << line;
  }
  // Evaluations after the rounds (of 20 episodes) that pass each multiple of 50.
  EXPECT_EQ(episodes, (std::set<std::string>{"episodes", "60", "100", "160", "200"}));
  EXPECT_EQ(after.back(), '\n');
}

TEST(TrainResume, AFinishedRunRefusesResumeAndKeepsItsFiles) {
  ScratchDir dir;
  const std::string config = small_config(dir);
  const std::string run_dir = dir.file("run");
  ASSERT_EQ(run_to_end(dir, train_args(config, run_dir, 50, false)).exit_code, 0);
  const std::string eval = testing::read_file(run_dir + "/eval.json");
  const std::string metrics = testing::read_file(run_dir + "/metrics.csv");
  const std::string model = testing::read_file(run_dir + "/model.sslrl");
  const Finished r = run_to_end(dir, train_args(config, run_dir, 50, true));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("holds a finished run of 50 episodes"), std::string::npos) << r.err;
  EXPECT_EQ(testing::read_file(run_dir + "/eval.json"), eval);
  EXPECT_EQ(testing::read_file(run_dir + "/metrics.csv"), metrics);
  EXPECT_EQ(testing::read_file(run_dir + "/model.sslrl"), model);
  // A larger budget continues it.
  const Finished more = run_to_end(dir, train_args(config, run_dir, 100, true));
  EXPECT_EQ(more.exit_code, 0) << more.err;
  EXPECT_NE(more.out.find("resuming after episode 50"), std::string::npos) << more.out;
  EXPECT_NE(more.out.find("trained 100 episodes"), std::string::npos) << more.out;
  const auto j = nlohmann::json::parse(testing::read_file(run_dir + "/eval.json"));
  EXPECT_EQ(j.at("training").at("episodes"), 100);
  EXPECT_GT(j.at("training").at("samples").get<int>(), 0);
}

// --precision float32 is part of the run: the checkpoint says so, a resume without it is
// refused by name, and the resume command the run prints carries it.
TEST(TrainResume, AResumeInAnotherPrecisionIsRefusedByName) {
  ScratchDir dir;
  const std::string config = small_config(dir);
  const std::string run_dir = dir.file("run");
  std::vector<std::string> args = train_args(config, run_dir, 50, false);
  args.insert(args.end(), {"--precision", "float32"});
  ASSERT_EQ(run_to_end(dir, args).exit_code, 0);
  const rl::LoadedModel m = rl::load_model(run_dir + "/model.sslrl");
  EXPECT_EQ(m.info.training_config.at("backprop").at("precision"), "float32");
  const Finished r = run_to_end(dir, train_args(config, run_dir, 100, true));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("training_config.backprop.precision"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("\"float32\" in the checkpoint, \"float64\" in this run"), std::string::npos) << r.err;
  args = train_args(config, run_dir, 100, true);
  args.insert(args.end(), {"--precision", "float32"});
  const Finished more = run_to_end(dir, args);
  EXPECT_EQ(more.exit_code, 0) << more.err;
  const Finished bad = run_to_end(dir, {SSLRL_BINARY, "train", config, "--out", dir.file("x"), "--precision", "float16"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("float16"), std::string::npos) << bad.err;
}

TEST(TrainResume, HostileCheckpointFieldsAreRefusedWithOneLineAndExitTwo) {
  ScratchDir dir;
  const std::string config = small_config(dir);
  const std::string run_dir = dir.file("run");
  ASSERT_EQ(run_to_end(dir, train_args(config, run_dir, 60, false)).exit_code, 0);
  const std::string model = run_dir + "/model.sslrl";
  const std::string pristine = testing::read_file(model);
  struct Case {
    const char* pointer;
    const char* value;
    const char* named;
  };
  const Case cases[] = {
      {"/episodes", "1e300", "'episodes' = 1e+300"},
      {"/episodes", "-5", "'episodes' = -5"},
      {"/training_state/episodes", "1e300", "training_state.episodes"},
      {"/training_state/replay/capacity", "-1", "training_state.replay.capacity"},
      {"/extra/run/seconds", "-1", "extra.run.seconds"},
      {"/extra/run/seconds", "\"long\"", "extra.run.seconds"},
      {"/extra/run/finished", "\"no\"", "extra.run.finished"},
      {"/extra/run/metrics", "[\"1,2\"]", "extra.run.metrics[0]"},
      {"/extra/run/metrics", "[\"99999,1,1,1,1,1,1,1,1,1,1,1,1,1,1\"]", "extra.run.metrics[0]"},
      {"/extra/experiment", "\"exp9_pass_moving\"", "extra.experiment"},
      {"/extra/variant", "7", "extra.variant"},
      {"/training_config/gamma", "0.5", "training_config.gamma"},
      {"/training_config/seed", "-1", "training_config"},
      {"/training_config/replay_window", "1e300", "replay_window"},
      {"/algorithm", "\"q_learning\"", "algorithm"},
  };
  for (const Case& c : cases) {
    testing::write_file(model, pristine);
    testing::edit_model_header(model, [&](nlohmann::json& j) {
      j[nlohmann::json::json_pointer(c.pointer)] = nlohmann::json::parse(c.value);
    });
    const std::string edited = testing::read_file(model);
    const Finished r = run_to_end(dir, train_args(config, run_dir, 100, true));
    EXPECT_EQ(r.exit_code, 2) << c.pointer << " = " << c.value << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.pointer << " = " << c.value << ": " << r.err;
    EXPECT_NE(r.err.find(model), std::string::npos) << r.err;
    EXPECT_EQ(testing::read_file(model), edited) << "the checkpoint is left as it was";
  }
  // A plain model (no training state) cannot be resumed exactly.
  testing::write_file(model, pristine);
  testing::edit_model_header(model, [](nlohmann::json& j) { j.erase("training_state"); });
  {
    // The header no longer declares the state values the file holds: refused as damaged.
    const Finished r = run_to_end(dir, train_args(config, run_dir, 100, true));
    EXPECT_EQ(r.exit_code, 2) << r.err;
  }
  testing::write_file(model, pristine);
  const rl::LoadedModel m = rl::load_model(model);
  rl::ModelInfo plain = m.info;
  plain.training_state.reset();
  rl::save_model(model, m.mlp, plain);
  const Finished r = run_to_end(dir, train_args(config, run_dir, 100, true));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("training_state: missing"), std::string::npos) << r.err;
  // Another seed is another run.
  testing::write_file(model, pristine);
  std::vector<std::string> args = train_args(config, run_dir, 100, true);
  args.insert(args.end(), {"--seed", "99"});
  const Finished seeded = run_to_end(dir, args);
  EXPECT_EQ(seeded.exit_code, 2);
  EXPECT_NE(seeded.err.find("training_config.seed"), std::string::npos) << seeded.err;
}

}  // namespace
}  // namespace sslrl::app
