#pragma once
// The policies the viewer and recordings play, each stepping a ShootTask one decision at a
// time while reporting every 60 Hz control step to an observer: the hand-coded shooter, a
// learned value function (greedy one-step look-ahead, as `sslrl eval --model` plays it) and
// uniformly random actions (drawn from the episode's own generator, as `sslrl eval --policy
// random` does).

#include <cstdint>
#include <memory>
#include <string>

#include "rl/mlp.hpp"
#include "rl/td_value_iteration.hpp"
#include "tasks/shoot_task.hpp"

namespace sslrl::web {

// An experiment as the viewer needs it (app builds it from its ExperimentConfig).
struct ViewerExperiment {
  std::string name;                  // e.g. exp1_stationary_ball
  std::string title;
  tasks::ShootTaskConfig task;
  double gamma = 0.95;               // the learner's discount, for the greedy look-ahead
  std::uint64_t test_seed = 0;       // live episodes start from the test episodes' seeds
  rl::MlpShape mlp;                  // the shape of this experiment's learned models
};

class EpisodePolicy {
 public:
  enum class Kind { handcoded, learned, random };

  static EpisodePolicy handcoded();
  static EpisodePolicy random();
  // `mlp` must take the task's features (checked when stepping).
  static EpisodePolicy learned(std::shared_ptr<const rl::Mlp> mlp, double gamma);

  Kind kind() const { return kind_; }
  // One decision of `task` from `s`, every control step reported to `on_frame`.
  rl::Transition step(const tasks::ShootTask& task, tasks::ShootState& s,
                      const tasks::FrameObserver& on_frame);

 private:
  explicit EpisodePolicy(Kind kind) : kind_(kind) {}

  Kind kind_;
  std::shared_ptr<const rl::Mlp> mlp_;
  double gamma_ = 0.0;
  const tasks::ShootTask* bound_task_ = nullptr;  // the task greedy_ looks ahead with
  std::unique_ptr<rl::ValueGreedyPolicy<tasks::ShootTask>> greedy_;
};

}  // namespace sslrl::web
