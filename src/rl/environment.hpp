#pragma once
// The interface between the learners and a task. rl knows nothing of soccer: a task (the
// soccer experiments, the toy chain in chain_env.hpp) is any type E with
//
//   typename E::State              trivially copyable; a clone is a plain copy, which is how
//                                  TD value iteration looks one step ahead for every action
//   int  num_actions() const       |A|, actions are 0 .. |A|-1
//   int  num_features() const      length of the feature vector the MLP reads
//   State reset(uint64 seed) const start state of an episode, a pure function of the seed
//   Transition step(State&, int a) const
//                                  advances the state in place by one control step
//   void features(const State&, std::span<double> out) const
//                                  writes num_features() doubles
//
// All randomness of a step must come from the state (for example a generator kept in it), so
// that the same state and action always give the same transition: the look-ahead's clone of
// the chosen action *is* the next state. The const members are called concurrently from the
// learner's threads, so they must not modify shared data.

#include <concepts>
#include <cstdint>
#include <span>
#include <type_traits>

namespace sslrl::rl {

// Outcome codes. 0 and 1 are fixed; a task numbers its failure kinds from 2 (ball lost,
// missed, saved, timeout, ...). The learners only distinguish "terminal or not" and count
// outcomes in evaluations.
inline constexpr int kOutcomeNone = 0;        // not terminal
inline constexpr int kOutcomeSuccess = 1;     // terminal, task succeeded
inline constexpr int kOutcomeTruncated = -1;  // set by the learner, never by a task: the
                                              // episode hit the learner's step cap

struct Transition {
  double reward = 0.0;
  bool terminal = false;
  int outcome = kOutcomeNone;  // kOutcomeNone while not terminal, else task-defined
};

template <class E>
concept Environment = requires(const E& env, typename E::State& s, const typename E::State& cs,
                               std::uint64_t seed, int a, std::span<double> out) {
  typename E::State;
  requires std::is_trivially_copyable_v<typename E::State>;
  { env.num_actions() } -> std::convertible_to<int>;
  { env.num_features() } -> std::convertible_to<int>;
  { env.reset(seed) } -> std::same_as<typename E::State>;
  { env.step(s, a) } -> std::same_as<Transition>;
  {env.features(cs, out)};
};

}  // namespace sslrl::rl
