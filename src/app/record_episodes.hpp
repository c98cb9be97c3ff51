#pragma once
// `sslrl eval --record DIR`: plays the evaluation's test episodes again with the same policy
// (the simulation is deterministic, so outcomes match the evaluation) and writes each as a
// recording with every 60 Hz frame and its events (io/recording.hpp), plus DIR/index.json,
// for the viewer's replay.

#include <array>
#include <filesystem>
#include <string>

#include "app/experiment.hpp"
#include "tasks/shoot_task.hpp"
#include "web/policy.hpp"

namespace sslrl::app {

struct RecordSummary {
  int episodes = 0;
  int goals = 0;
  std::filesystem::path index;  // DIR/index.json
};

// Creates `dir` if missing; throws InputError if it cannot be a directory.
void prepare_record_dir(const std::filesystem::path& dir);

RecordSummary record_episodes(const ExperimentConfig& x, const tasks::ShootTask& task,
                              web::EpisodePolicy policy, const std::string& policy_name,
                              int episodes, const std::filesystem::path& dir);

}  // namespace sslrl::app
