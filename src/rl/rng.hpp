#pragma once
// rl's random generator: xoshiro256** (Blackman and Vigna 2018) seeded through splitmix64.
// Written here instead of using <random> because the standard distributions are not specified
// bit for bit (libstdc++ and libc++ give different numbers for the same engine), and learning
// runs must be reproducible from a seed on every platform. rl keeps its own copy rather than
// sharing sim's: the two layers are independent.

#include <cstdint>

namespace sslrl::rl {

// One step of splitmix64 (Steele, Lea and Flood 2014): advances `x` and returns a well-mixed
// 64-bit value. Used for seeding and for deriving independent seeds from (seed, index).
constexpr std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A seed for stream `stream`, item `index` of a run seeded with `seed`. Streams keep the
// generators of different purposes (environment start states, exploration, shuffling)
// independent even when they share an index, and nearby run seeds do not share episodes
// (which plain seed + index would do: run 1 episode 1 == run 2 episode 0).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  std::uint64_t x = seed;
  std::uint64_t h = splitmix64(x);
  x = h ^ (stream * 0xD6E8FEB86659FD93ULL);
  h = splitmix64(x);
  x = h ^ index;
  return splitmix64(x);
}

class Rng {
 public:
  constexpr Rng() : Rng(0) {}
  explicit constexpr Rng(std::uint64_t seed) {
    for (auto& w : s_) w = splitmix64(seed);
  }
  // For reference-vector tests: the raw 256-bit state (must not be all zero).
  static constexpr Rng from_state(std::uint64_t a, std::uint64_t b, std::uint64_t c,
                                  std::uint64_t d) {
    Rng r;
    r.s_[0] = a;
    r.s_[1] = b;
    r.s_[2] = c;
    r.s_[3] = d;
    return r;
  }

  constexpr std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1) from the top 53 bits.
  constexpr double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below n / 2^64).
  constexpr std::uint64_t below(std::uint64_t n) {
    __extension__ using u128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<u128>(next()) * n) >> 64);
  }
  int below(int n) { return static_cast<int>(below(static_cast<std::uint64_t>(n))); }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace sslrl::rl
