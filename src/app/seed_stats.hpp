#pragma once
// Success rates over training seeds: what the report concludes from. One training seed moves
// a learned skill's success rate by more than the differences between policies, so every
// learner is trained with K seeds and summarised by the mean, the range and a bootstrap
// interval of the mean that carries both sources of chance: which seeds were drawn (the
// seeds are resampled) and which test outcomes each seed's 500 episodes happened to give
// (each resampled seed's successes are redrawn, binomially, from its rate shrunk as
// Agresti-Coull's (s + 2) / (n + 4), so that 0 % and 100 % keep an interval). A comparison with
// a baseline bootstraps the difference of the means in the same way (the baseline's own
// episodes redrawn too) and calls it "better" or "worse" only when the 95% interval of the
// difference excludes 0. Deterministic: the draws come from a fixed seed.

#include <cstdint>
#include <span>
#include <string>

#include "tasks/evaluation.hpp"

namespace sslrl::app {

struct SeedSummary {
  int seeds = 0;
  double mean = 0.0;             // mean success rate over seeds, 0..1
  double min = 0.0, max = 0.0;   // the range over seeds
  double lo = 0.0, hi = 0.0;     // 95% bootstrap interval of the mean
};

struct SeedComparison {
  double difference = 0.0;      // mean over seeds minus the baseline's rate
  double lo = 0.0, hi = 0.0;     // its 95% bootstrap interval
  std::string verdict;          // "better", "worse" or "same"
};

inline constexpr int kBootstrapReplicates = 4000;
inline constexpr std::uint64_t kBootstrapSeed = 2015;

// Throws std::invalid_argument for no runs or a run without episodes.
SeedSummary summarize_seeds(std::span<const tasks::EvaluationSummary> runs,
                            int replicates = kBootstrapReplicates);
// `runs` (one per training seed) against `baseline` (one evaluation on the same test episodes).
// Two sets of runs (two learners, each with its seeds): mean(a) - mean(b), both resampled.
SeedComparison compare_seed_sets(std::span<const tasks::EvaluationSummary> a,
                                 std::span<const tasks::EvaluationSummary> b, int replicates = kBootstrapReplicates);
SeedComparison compare_seeds(std::span<const tasks::EvaluationSummary> runs, const tasks::EvaluationSummary& baseline,
                             int replicates = kBootstrapReplicates);

}  // namespace sslrl::app
