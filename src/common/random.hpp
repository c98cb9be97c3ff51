#pragma once
// The project's random generator, shared by sim and rl (which never include each other):
// xoshiro256** (Blackman and Vigna 2018) seeded through splitmix64 (Steele, Lea and Flood
// 2014). Written here rather than taken from <random> because sim::State must stay small and
// trivially copyable (std::mt19937_64 is 2.5 KB) and because the standard distributions are
// not specified bit for bit: ours give the same numbers with any standard library (normal()
// calls std::log and std::cos, so across different libm builds it may differ in the last
// bit; the same binary and libm always agree).

#include <cmath>
#include <cstdint>

namespace sslrl {

// One step of splitmix64: advances `x` and returns a well-mixed 64-bit value.
constexpr std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A seed for stream `stream`, item `index` of a run seeded with `seed`. Streams keep the
// generators of different purposes (start states, exploration, shuffling) independent even
// when they share an index, and nearby run seeds do not share items (which plain
// seed + index would do: run 1 item 1 == run 2 item 0).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  std::uint64_t x = seed;
  std::uint64_t h = splitmix64(x);
  x = h ^ (stream * 0xD6E8FEB86659FD93ULL);
  h = splitmix64(x);
  x = h ^ index;
  return splitmix64(x);
}

// Trivially copyable: a copy continues the same sequence (how sim::State clones).
struct Rng {
  std::uint64_t s[4];  // the 256-bit state; never all zero

  constexpr Rng() : Rng(0) {}
  explicit constexpr Rng(std::uint64_t seed) : s{} {
    for (auto& w : s) w = splitmix64(seed);
  }
  static constexpr Rng from_seed(std::uint64_t seed) { return Rng(seed); }
  // For reference-vector tests: the raw state (must not be all zero).
  static constexpr Rng from_state(std::uint64_t a, std::uint64_t b, std::uint64_t c,
                                  std::uint64_t d) {
    Rng r;
    r.s[0] = a;
    r.s[1] = b;
    r.s[2] = c;
    r.s[3] = d;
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
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below n / 2^64).
  constexpr std::uint64_t below(std::uint64_t n) {
    __extension__ using u128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<u128>(next()) * n) >> 64);
  }
  constexpr int below(int n) { return static_cast<int>(below(static_cast<std::uint64_t>(n))); }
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

}  // namespace sslrl
