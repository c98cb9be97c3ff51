#pragma once
// rl's generator and seed derivation are the project's (common/random.hpp).

#include "common/random.hpp"

namespace sslrl::rl {
using sslrl::derive_seed;
using sslrl::Rng;
using sslrl::splitmix64;
}  // namespace sslrl::rl
