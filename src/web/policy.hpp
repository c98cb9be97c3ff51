#pragma once
// The policies the viewer and recordings play, each stepping a ShootTask episode one decision
// at a time while reporting every 60 Hz control step to an observer: the fair hand-coded
// shooter, the first (simple) hand-coded shooter, a learned value function (greedy one-step
// look-ahead on the agent's model, as `sslrl eval --model` plays it) and uniformly random
// actions (from a generator seeded by the episode's seed, as `sslrl eval --policy random`
// does). Every one decides from the agent's view, never from the world.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rl/mlp.hpp"
#include "rl/rng.hpp"
#include "rl/learned_policy.hpp"
#include "tasks/shoot_task.hpp"

namespace sslrl::web {

// An experiment as the viewer needs it (app builds it from its ExperimentConfig).
struct ViewerExperiment {
  std::string name;                  // e.g. exp1_stationary_ball
  std::string title;
  tasks::ShootTaskConfig task;
  double gamma = 0.95;               // the learner's discount, for the greedy look-ahead
  std::uint64_t test_seed = 0;       // live episodes start from the test episodes' seeds
  std::vector<rl::MlpShape> mlp_shapes;  // the shapes of its learned models: V(s), Q(s, .)
};

class EpisodePolicy {
 public:
  enum class Kind { handcoded, handcoded_simple, learned, random };

  static EpisodePolicy handcoded();
  static EpisodePolicy handcoded_simple();
  static EpisodePolicy random();
  // `mlp` must take the task's features (checked when stepping).
  static EpisodePolicy learned(std::shared_ptr<const rl::Mlp> mlp, double gamma);

  Kind kind() const { return kind_; }
  // One decision of `task` in episode `e`, every control step reported to `on_frame`.
  rl::Transition step(const tasks::ShootTask& task, tasks::ShootEpisode& e,
                      const tasks::FrameObserver& on_frame);

 private:
  explicit EpisodePolicy(Kind kind) : kind_(kind) {}

  Kind kind_;
  std::shared_ptr<const rl::Mlp> mlp_;
  double gamma_ = 0.0;
  const tasks::ShootTask* bound_task_ = nullptr;  // the task greedy_ / agent_ belong to
  std::unique_ptr<rl::LearnedPolicy<tasks::ShootTask>> greedy_;
  std::unique_ptr<tasks::HandcodedAgent> agent_;
  rl::Rng rng_{0};
};

}  // namespace sslrl::web
