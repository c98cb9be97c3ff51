#include "rl/fast_exp.hpp"

namespace sslrl::rl {

void sigmoid_f32(float* p, std::ptrdiff_t n, float c) {
  for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = 1.0f / (1.0f + fast_expf(-c * p[i]));
}

}  // namespace sslrl::rl
