#include "web/policy.hpp"

#include <stdexcept>

namespace sslrl::web {

EpisodePolicy EpisodePolicy::handcoded() { return EpisodePolicy(Kind::handcoded); }
EpisodePolicy EpisodePolicy::random() { return EpisodePolicy(Kind::random); }

EpisodePolicy EpisodePolicy::learned(std::shared_ptr<const rl::Mlp> mlp, double gamma) {
  if (!mlp) throw std::invalid_argument("learned policy without a network");
  EpisodePolicy p(Kind::learned);
  p.mlp_ = std::move(mlp);
  p.gamma_ = gamma;
  return p;
}

rl::Transition EpisodePolicy::step(const tasks::ShootTask& task, tasks::ShootState& s,
                                   const tasks::FrameObserver& on_frame) {
  switch (kind_) {
    case Kind::handcoded:
      return task.step_handcoded(s, task.handcoded_params(), on_frame);
    case Kind::random: {
      const int a = static_cast<int>(s.world.rng.below(static_cast<std::uint64_t>(task.num_actions())));
      return task.step(s, a, on_frame);
    }
    case Kind::learned: {
      if (bound_task_ != &task) {
        if (mlp_->num_inputs() != task.num_features()) {
          throw std::invalid_argument("the learned model does not take this task's features");
        }
        greedy_ = std::make_unique<rl::ValueGreedyPolicy<tasks::ShootTask>>(task, *mlp_, gamma_);
        bound_task_ = &task;
      }
      return task.step(s, (*greedy_)(s), on_frame);
    }
  }
  throw std::logic_error("unknown policy kind");
}

}  // namespace sslrl::web
