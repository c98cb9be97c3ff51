#pragma once
// The simulator's generator is the project's (common/random.hpp), kept inside State.

#include "common/random.hpp"

namespace sslrl::sim {
using sslrl::Rng;
}  // namespace sslrl::sim
