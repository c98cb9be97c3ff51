#include "app/seed_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "common/random.hpp"

namespace sslrl::app {

namespace {

void check(std::span<const tasks::EvaluationSummary> runs, int replicates) {
  if (runs.empty()) throw std::invalid_argument("seed statistics: no runs");
  for (const tasks::EvaluationSummary& r : runs) {
    if (r.episodes <= 0) throw std::invalid_argument("seed statistics: a run without test episodes");
  }
  if (replicates < 1) throw std::invalid_argument(fmt::format("seed statistics: {} bootstrap replicates", replicates));
}

// Successes of n episodes that each succeed with probability p, as a rate.
double redraw(Rng& rng, int n, double p) {
  int k = 0;
  for (int i = 0; i < n; ++i) k += rng.uniform() < p ? 1 : 0;
  return static_cast<double>(k) / n;
}

// One bootstrap replicate of the mean over seeds: K seeds drawn with replacement, each one's
// test outcomes redrawn.
double replicate_mean(Rng& rng, std::span<const tasks::EvaluationSummary> runs) {
  const int k = static_cast<int>(runs.size());
  double sum = 0.0;
  for (int i = 0; i < k; ++i) {
    const tasks::EvaluationSummary& r = runs[static_cast<std::size_t>(rng.below(k))];
    // Redrawn from the Agresti-Coull rate (s + 2) / (n + 4), so that a run of 0 or n
    // successes still carries its episodes' chance (the raw rate would redraw it exactly).
    sum += redraw(rng, r.episodes, (r.successes + 2.0) / (r.episodes + 4.0));
  }
  return sum / k;
}

// The 2.5 % and 97.5 % points of `v` (sorted in place).
std::pair<double, double> interval95(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace

SeedSummary summarize_seeds(std::span<const tasks::EvaluationSummary> runs, int replicates) {
  check(runs, replicates);
  SeedSummary s;
  s.seeds = static_cast<int>(runs.size());
  s.min = 1.0;
  s.max = 0.0;
  for (const tasks::EvaluationSummary& r : runs) {
    s.mean += r.success_rate();
    s.min = std::min(s.min, r.success_rate());
    s.max = std::max(s.max, r.success_rate());
  }
  s.mean /= s.seeds;
  Rng rng(kBootstrapSeed);
  std::vector<double> means(static_cast<std::size_t>(replicates));
  for (double& m : means) m = replicate_mean(rng, runs);
  std::tie(s.lo, s.hi) = interval95(means);
  return s;
}

SeedComparison compare_seed_sets(std::span<const tasks::EvaluationSummary> a,
                                 std::span<const tasks::EvaluationSummary> b, int replicates) {
  check(a, replicates);
  check(b, replicates);
  const auto mean = [](std::span<const tasks::EvaluationSummary> runs) {
    double m = 0.0;
    for (const tasks::EvaluationSummary& r : runs) m += r.success_rate();
    return m / static_cast<double>(runs.size());
  };
  SeedComparison c;
  c.difference = mean(a) - mean(b);
  Rng rng(derive_seed(kBootstrapSeed, 1, 0));
  std::vector<double> d(static_cast<std::size_t>(replicates));
  for (double& x : d) {
    const double ma = replicate_mean(rng, a);
    x = ma - replicate_mean(rng, b);
  }
  std::tie(c.lo, c.hi) = interval95(d);
  c.verdict = c.lo > 0.0 ? "better" : c.hi < 0.0 ? "worse" : "same";
  return c;
}

SeedComparison compare_seeds(std::span<const tasks::EvaluationSummary> runs, const tasks::EvaluationSummary& baseline,
                             int replicates) {
  return compare_seed_sets(runs, std::span(&baseline, 1), replicates);
}

}  // namespace sslrl::app
