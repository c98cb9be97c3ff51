#include "app/record_episodes.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/train_command.hpp"
#include "io/recording.hpp"
#include "test_util.hpp"

namespace sslrl::app {
namespace {

// Recording replays the evaluation's episodes: per outcome, the same counts as the
// evaluation of the same policy on the same test seeds, and each goal's time matches its
// frames.
void expect_recording_matches_evaluation(web::EpisodePolicy policy, const std::string& name,
                                         const tasks::EvaluationSummary& evaluated, int episodes) {
  testing::ScratchDir dir;
  const ExperimentConfig x = default_experiment();
  const tasks::ShootTask task(x.task);
  const RecordSummary r = record_episodes(x, task, std::move(policy), name, episodes, dir.path());
  EXPECT_EQ(r.episodes, episodes);
  EXPECT_EQ(r.goals, evaluated.successes);
  const auto index = nlohmann::json::parse(testing::read_file(r.index.string()));
  ASSERT_EQ(index["episodes"].size(), static_cast<std::size_t>(episodes));
  std::array<int, tasks::kNumOutcomes + 1> counts{};
  for (const auto& e : index["episodes"]) {
    const std::string file = (dir.path() / e["file"].get<std::string>()).string();
    const io::Recording rec = io::decode_recording(testing::read_file(file), file);
    EXPECT_EQ(rec.policy, name);
    EXPECT_EQ(rec.outcome, e["outcome"]);
    ASSERT_GE(rec.frames.size(), 2u);
    EXPECT_EQ(rec.frames.front().step, 0u);
    for (std::size_t i = 1; i < rec.frames.size(); ++i) EXPECT_EQ(rec.frames[i].step, i) << "one frame per control step";
    for (int o = 0; o < tasks::kNumOutcomes; ++o) counts[o] += rec.outcome == tasks::outcome_name(o);
    if (rec.outcome == "goal") {
      ASSERT_TRUE(rec.time_to_goal);
      bool goal_frame = false;
      for (const io::Frame& f : rec.frames) {
        for (const io::FrameEvent& ev : f.events) {
          if (ev.type == "goal") {
            goal_frame = true;
            EXPECT_NEAR(f.time, *rec.time_to_goal, 1e-3);
          }
        }
      }
      EXPECT_TRUE(goal_frame);
    }
  }
  for (int o = 1; o < tasks::kNumOutcomes; ++o) {
    EXPECT_EQ(counts[o], evaluated.count(o)) << tasks::outcome_name(o);
  }
}

TEST(RecordEpisodes, HandcodedRecordingsMatchTheEvaluation) {
  const ExperimentConfig x = default_experiment();
  const tasks::ShootTask task(x.task);
  expect_recording_matches_evaluation(web::EpisodePolicy::handcoded(), "handcoded",
                                      evaluate_handcoded(x, task, 8, 2), 8);
}

TEST(RecordEpisodes, RandomRecordingsMatchTheEvaluation) {
  const ExperimentConfig x = default_experiment();
  const tasks::ShootTask task(x.task);
  expect_recording_matches_evaluation(web::EpisodePolicy::random(), "random",
                                      evaluate_random(x, task, 8, 2), 8);
}

TEST(RecordEpisodes, LearnedRecordingsMatchTheEvaluation) {
  const ExperimentConfig x = default_experiment();
  const tasks::ShootTask task(x.task);
  auto mlp = std::make_shared<const rl::Mlp>(x.mlp, x.mlp_seed);
  expect_recording_matches_evaluation(web::EpisodePolicy::learned(mlp, x.learner.gamma), "learned",
                                      evaluate_learned(x, task, *mlp, 4, 2), 4);
}

}  // namespace
}  // namespace sslrl::app
