#pragma once
// The greedy policy of a learned network, whichever learner made it: a network with one
// output is a state-value function V(s) (TD value iteration) and plays the one-step
// look-ahead on the agent's model; a network with one output per action is Q(s, .)
// (Q-learning) and plays argmax_a Q(s, a). Both decide from the agent's view only.

#include <fmt/format.h>

#include <optional>
#include <stdexcept>

#include "rl/environment.hpp"
#include "rl/mlp.hpp"
#include "rl/q_learning.hpp"
#include "rl/td_value_iteration.hpp"

namespace sslrl::rl {

template <Environment E>
class LearnedPolicy {
 public:
  // Throws std::invalid_argument when the network fits neither form for `env`.
  LearnedPolicy(const E& env, const Mlp& mlp, double gamma) {
    if (mlp.num_inputs() != env.num_features()) {
      throw std::invalid_argument(fmt::format("the learned model takes {} inputs, the task has {} features",
                                              mlp.num_inputs(), env.num_features()));
    }
    if (mlp.num_outputs() == 1) {
      value_.emplace(env, mlp, gamma);
    } else if (mlp.num_outputs() == env.num_actions()) {
      q_.emplace(env, mlp);
    } else {
      throw std::invalid_argument(fmt::format(
          "the learned model has {} outputs: neither a value function (1) nor Q(s, .) for the task's {} actions",
          mlp.num_outputs(), env.num_actions()));
    }
  }
  int operator()(const typename E::View& v) { return value_ ? (*value_)(v) : (*q_)(v); }
  // The look-ahead of the last decision of a value-function policy (nullptr for Q).
  const Lookahead<E>* lookahead() const { return value_ ? &value_->lookahead() : nullptr; }

 private:
  std::optional<ValueGreedyPolicy<E>> value_;
  std::optional<QGreedyPolicy<E>> q_;
};

}  // namespace sslrl::rl
