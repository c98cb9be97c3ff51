#pragma once
// ChainEnv that counts its step() calls, to measure what each learner costs in environment
// steps (the thesis' argument for V(s) over Q(s, a) is about such costs).

#include <atomic>

#include "rl/chain_env.hpp"

namespace sslrl::rl::testing {

struct CountingChain : ChainEnv {
  using ChainEnv::ChainEnv;
  std::atomic<long>* steps = nullptr;
  Transition step(State& s, int a) const {
    if (steps) steps->fetch_add(1, std::memory_order_relaxed);
    return ChainEnv::step(s, a);
  }
};

}  // namespace sslrl::rl::testing
