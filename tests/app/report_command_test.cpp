#include "app/report_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "app/figures.hpp"
#include "app/scene.hpp"
#include "test_util.hpp"

namespace sslrl::app {
namespace {

namespace fs = std::filesystem;

// Experiment 1 with both learners and `seeds` seeds, on a budget small enough for a test.
ReportOptions tiny_exp1(const testing::ScratchDir& dir, int seeds) {
  ReportOptions o;
  o.experiments = "exp1";
  o.out = dir.file("report");
  o.seeds = seeds;
  o.episodes = 20;
  o.test_episodes = 8;
  o.figures = false;
  o.threads = 2;
  return o;
}

TEST(Report, TinyBudgetWritesEveryPromisedFileAndReusesItsModels) {
  if (gnuplot_version().empty()) GTEST_SKIP() << "gnuplot is not installed (scripts/install-deps.sh installs it)";
  testing::ScratchDir dir;
  ReportOptions o;
  o.experiments = "exp3,exp8";
  o.out = dir.file("report");
  o.episodes = 40;
  o.test_episodes = 12;
  o.trajectories = 2;
  o.threads = 2;
  std::ostringstream log;
  ASSERT_EQ(run_report(o, log), 0);
  const fs::path r = o.out;
  for (const char* f : {"results.md", "results.csv", "summary.csv", "index.html", "figures/success_rates.svg"}) {
    EXPECT_TRUE(fs::is_regular_file(r / f)) << f;
    EXPECT_GT(fs::file_size(r / f), 200u) << f;
  }
  for (const char* id : {"exp3_static_keeper", "exp8_pass"}) {
    for (const char* fig : {"_learning.svg", "_value.svg", "_trajectories.svg", "_outcomes.svg"}) {
      const fs::path p = r / "figures" / (std::string(id) + fig);
      ASSERT_TRUE(fs::is_regular_file(p)) << p;
      EXPECT_NE(testing::read_file(p.string()).find("<svg"), std::string::npos) << p;
    }
    EXPECT_TRUE(fs::is_regular_file(r / "weights" / (std::string(id) + ".md")));
    EXPECT_TRUE(fs::is_regular_file(r / "weights" / (std::string(id) + "-q_learning.md")));
    for (const char* learner : {"td_value_iteration", "q_learning"}) {
      EXPECT_TRUE(fs::is_regular_file(r / "runs" / id / learner / "seed-1" / "model.sslrl")) << learner;
    }
    const std::string html = testing::read_file((r / "index.html").string());
    EXPECT_NE(html.find(std::string("figures/") + id + "_value.svg"), std::string::npos);
  }
  const std::string csv = testing::read_file((r / "results.csv").string());
  // Header + per experiment and world: two learners' runs, the hand-coded baseline, two
  // untrained networks; and the first baseline in the realistic world.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * (3 * 5 + 1));
  for (const char* w : {",ideal,", ",realistic,", ",grsim,"}) EXPECT_NE(csv.find(w), std::string::npos) << w;
  for (const char* p : {",q_learning,1,", ",td_value_iteration,1,", ",handcoded,,", ",untrained_q_learning,,"}) {
    EXPECT_NE(csv.find(p), std::string::npos) << p;
  }
  EXPECT_NE(csv.find("exp8_pass,"), std::string::npos);
  EXPECT_NE(csv.find(",false\n"), std::string::npos);       // trained, not reused
  const std::string md = testing::read_file((r / "results.md").string());
  EXPECT_NE(md.find("| Experiment 3: shooting against a static goalkeeper"), std::string::npos);
  EXPECT_NE(md.find("## Where the skills hold"), std::string::npos);
  EXPECT_NE(md.find("## Conclusions, from the seed distributions"), std::string::npos);
  EXPECT_NE(md.find("## What each learner cost"), std::string::npos);
  EXPECT_NE(log.str().find("exp8_pass q_learning seed 1"), std::string::npos) << log.str();

  // A second run finds the finished models and reuses them.
  std::ostringstream again;
  ASSERT_EQ(run_report(o, again), 0);
  EXPECT_NE(again.str().find("reusing the model"), std::string::npos) << again.str();
  const std::string csv2 = testing::read_file((r / "results.csv").string());
  EXPECT_EQ(csv2.find(",false\n"), std::string::npos);
  // The same numbers either way: only the reused column differs.
  std::string expected = csv;
  for (std::size_t p; (p = expected.find(",false\n")) != std::string::npos;) expected.replace(p, 7, ",true\n");
  EXPECT_EQ(csv2, expected);
}

TEST(Report, AChangedBudgetRetrainsInsteadOfReusing) {
  testing::ScratchDir dir;
  ReportOptions o;
  o.experiments = "exp1";
  o.out = dir.file("report");
  o.episodes = 20;
  o.test_episodes = 5;
  o.figures = false;
  o.threads = 1;
  std::ostringstream a, b;
  ASSERT_EQ(run_report(o, a), 0);
  o.episodes = 30;
  ASSERT_EQ(run_report(o, b), 0);
  EXPECT_EQ(b.str().find("reusing"), std::string::npos);
  EXPECT_NE(b.str().find("training 30 episodes"), std::string::npos);
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "figures" / "success_rates.svg"));
}

// A report in float32 trains its own models (a float64 model of the same config is not
// reused), says so in results.md, and reuses them when run again in float32.
TEST(Report, AnotherPrecisionRetrainsAndTheResultsSaySo) {
  testing::ScratchDir dir;
  ReportOptions o = tiny_exp1(dir, 1);
  o.learners = "td_value_iteration";
  std::ostringstream a, b, c;
  ASSERT_EQ(run_report(o, a), 0);
  EXPECT_NE(testing::read_file(o.out + "/results.md").find("Back-propagation in float64."), std::string::npos);
  o.precision = "float32";
  ASSERT_EQ(run_report(o, b), 0);
  EXPECT_EQ(b.str().find("reusing"), std::string::npos) << b.str();
  EXPECT_NE(b.str().find("training 20 episodes"), std::string::npos) << b.str();
  EXPECT_NE(testing::read_file(o.out + "/results.md").find("Back-propagation in float32 (--precision"),
            std::string::npos);
  ASSERT_EQ(run_report(o, c), 0);
  EXPECT_NE(c.str().find("reusing"), std::string::npos) << c.str();
}

// The results table without its wall and CPU time columns.
std::string rates_only(const std::string& csv) {
  std::string out;
  std::stringstream ss(csv);
  for (std::string line; std::getline(ss, line);) {
    // Drop "training_seconds" and "training_cpu_seconds", the third and second fields from the end.
    const auto reused = line.rfind(',');
    const auto cpu = line.rfind(',', reused - 1);
    const auto seconds = line.rfind(',', cpu - 1);
    out += line.substr(0, seconds) + line.substr(reused) + "\n";
  }
  return out;
}

TEST(Report, ResultsAreTheSameWhateverTheNumberOfJobs) {
  testing::ScratchDir dir;
  ReportOptions o;
  o.experiments = "exp1,exp4,exp9";
  o.episodes = 30;
  o.test_episodes = 10;
  o.figures = false;
  o.threads = 2;
  std::string tables[2];
  for (int jobs : {1, 2}) {
    o.jobs = jobs;
    o.out = dir.file(fmt::format("report{}", jobs));
    std::ostringstream log;
    ASSERT_EQ(run_report(o, log), 0);
    EXPECT_NE(log.str().find(fmt::format("{} at a time", jobs)), std::string::npos) << log.str();
    tables[jobs - 1] = rates_only(testing::read_file(o.out + "/results.csv"));
  }
  EXPECT_EQ(tables[0], tables[1]);
  EXPECT_NE(tables[0].find("exp9_pass_moving,"), std::string::npos);
}

TEST(Report, EverySeedOfEveryLearnerGetsARunAndTheSummaryHasTheirStatistics) {
  testing::ScratchDir dir;
  const ReportOptions o = tiny_exp1(dir, 3);
  std::ostringstream log;
  ASSERT_EQ(run_report(o, log), 0);
  for (const char* learner : {"td_value_iteration", "q_learning"}) {
    for (int seed : {1, 2, 3}) {
      const fs::path run = fs::path(o.out) / "runs" / "exp1_stationary_ball" / learner / fmt::format("seed-{}", seed);
      ASSERT_TRUE(fs::is_regular_file(run / "eval.json")) << run;
      // Each run is trained with its own seed.
      EXPECT_NE(testing::read_file((run / "eval.json").string()).find(fmt::format("\"seed\": {}", seed)),
                std::string::npos);
    }
  }
  const std::string summary = testing::read_file(o.out + "/summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 1 + 3 * 2);  // worlds x learners
  EXPECT_NE(summary.find("exp1_stationary_ball,realistic,q_learning,3,"), std::string::npos) << summary;
  const std::string md = testing::read_file(o.out + "/results.md");
  EXPECT_NE(md.find("Each learner was trained with 3 seeds"), std::string::npos);
  EXPECT_NE(md.find("TD V(s) against Q-learning"), std::string::npos);
  // Three seeds of each learner and the baselines: 7 units.
  EXPECT_NE(log.str().find("7 units"), std::string::npos) << log.str();
}

TEST(Report, ACpuTimeThatAReusedRunDidNotRecordIsUnknownNotZero) {
  testing::ScratchDir dir;
  const ReportOptions o = tiny_exp1(dir, 2);
  std::ostringstream log;
  ASSERT_EQ(run_report(o, log), 0);
  const std::string md = testing::read_file(o.out + "/results.md");
  EXPECT_NE(md.find("training CPU time over the 2 experiment-and-seed pairs that recorded it for both"), std::string::npos)
      << md;
  // Seed 1's run as an older version left it: no CPU time in its eval.json.
  const fs::path eval = fs::path(o.out) / "runs" / "exp1_stationary_ball" / "td_value_iteration" / "seed-1" / "eval.json";
  nlohmann::json j = nlohmann::json::parse(testing::read_file(eval.string()));
  ASSERT_TRUE(j.at("training").contains("cpu_seconds"));
  j["training"].erase("cpu_seconds");
  testing::write_file(eval.string(), j.dump(2));
  std::ostringstream again;
  ASSERT_EQ(run_report(o, again), 0);
  const std::string md2 = testing::read_file(o.out + "/results.md");
  // The mean is over the seed that has one, and says so; the comparison leaves that seed out.
  EXPECT_NE(md2.find("(1 of 2 seeds)"), std::string::npos) << md2;
  EXPECT_NE(md2.find("training CPU time over the 1 experiment-and-seed pairs that recorded it for both"), std::string::npos)
      << md2;
  const std::string csv = testing::read_file(o.out + "/results.csv");
  const std::size_t seed1 = csv.find(",td_value_iteration,1,");
  ASSERT_NE(seed1, std::string::npos) << csv;
  const std::string row = csv.substr(seed1, csv.find('\n', seed1) - seed1);
  EXPECT_NE(row.find(",,true"), std::string::npos) << row;  // training seconds, no CPU, reused
}

TEST(Report, UnknownLearnerAndResumeWithoutRunsAreRefusedBeforeAnyWork) {
  testing::ScratchDir dir;
  ReportOptions o;
  o.out = dir.file("report");
  o.learners = "td_value_iteration,sarsa";
  std::ostringstream log;
  EXPECT_THROW(run_report(o, log), InputError);
  o.learners = "q_learning";
  o.resume = true;
  try {
    run_report(o, log);
    FAIL() << "--resume of an empty directory ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no report runs"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.out));
}

TEST(Report, UnknownExperimentIsRefusedBeforeAnyWork) {
  testing::ScratchDir dir;
  ReportOptions o;
  o.experiments = "exp1,exp42";
  o.out = dir.file("report");
  std::ostringstream log;
  EXPECT_THROW(run_report(o, log), InputError);
  EXPECT_FALSE(fs::exists(o.out));
}

}  // namespace
}  // namespace sslrl::app
