#include "web/policy.hpp"

#include <stdexcept>

namespace sslrl::web {

EpisodePolicy EpisodePolicy::handcoded() { return EpisodePolicy(Kind::handcoded); }
EpisodePolicy EpisodePolicy::handcoded_simple() { return EpisodePolicy(Kind::handcoded_simple); }
EpisodePolicy EpisodePolicy::random() { return EpisodePolicy(Kind::random); }

EpisodePolicy EpisodePolicy::learned(std::shared_ptr<const rl::Mlp> mlp, double gamma) {
  if (!mlp) throw std::invalid_argument("learned policy without a network");
  EpisodePolicy p(Kind::learned);
  p.mlp_ = std::move(mlp);
  p.gamma_ = gamma;
  return p;
}

rl::Transition EpisodePolicy::step(const tasks::ShootTask& task, tasks::ShootEpisode& e,
                                   const tasks::FrameObserver& on_frame) {
  const bool first = e.decisions() == 0;
  if (bound_task_ != &task) {
    greedy_.reset();
    agent_.reset();
    bound_task_ = &task;
  }
  switch (kind_) {
    case Kind::handcoded:
    case Kind::handcoded_simple: {
      if (!agent_) {
        agent_ = kind_ == Kind::handcoded
                     ? std::make_unique<tasks::HandcodedAgent>(task)
                     : std::make_unique<tasks::HandcodedAgent>(task, skills::simple_shoot_params(), false);
      }
      if (first) agent_->reset();
      return task.step(e, *agent_, &on_frame);
    }
    case Kind::random: {
      if (first) rng_ = rl::Rng(rl::derive_seed(e.seed(), rl::kExploreStream, 0));
      return task.step(e, rng_.below(task.num_actions()), on_frame);
    }
    case Kind::learned: {
      if (!greedy_) {
        if (mlp_->num_inputs() != task.num_features()) {
          throw std::invalid_argument("the learned model does not take this task's features");
        }
        greedy_ = std::make_unique<rl::LearnedPolicy<tasks::ShootTask>>(task, *mlp_, gamma_);
      }
      return task.step(e, (*greedy_)(task.view(e)), on_frame);
    }
  }
  throw std::logic_error("unknown policy kind");
}

}  // namespace sslrl::web
