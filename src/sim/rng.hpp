#pragma once
// The simulator's random generator: xoshiro256** (Blackman and Vigna), seeded by splitmix64.
// Written here rather than taken from <random> because State must stay small and trivially
// copyable (std::mt19937_64 is 2.5 KB), and because the standard distributions are not
// specified bit for bit: ours are, so a seed gives the same numbers with any standard library
// (normal() calls std::log and std::cos, so across different libm builds it may differ in the
// last bit; the same binary and libm always agree).

#include <cmath>
#include <cstdint>

namespace sslrl::sim {

struct Rng {
  std::uint64_t s[4] = {0, 0, 0, 0};

  static constexpr std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  static constexpr Rng from_seed(std::uint64_t seed) {
    Rng r;
    for (auto& w : r.s) w = splitmix64(seed);
    return r;
  }

  constexpr std::uint64_t next() {
    const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
    const std::uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  constexpr double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-32 for n < 2^32).
  constexpr std::uint64_t below(std::uint64_t n) {
    __extension__ using u128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<u128>(next()) * n) >> 64);
  }
  // Standard normal by Box-Muller; one value per call so the sequence depends on nothing else.
  double normal() {
    constexpr double kTwoPi = 6.28318530717958647692;
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
};

}  // namespace sslrl::sim
