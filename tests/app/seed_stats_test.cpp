#include "app/seed_stats.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace sslrl::app {
namespace {

tasks::EvaluationSummary rate(int successes, int episodes = 500) {
  tasks::EvaluationSummary s;
  s.episodes = episodes;
  s.successes = successes;
  return s;
}

TEST(SeedStats, MeanAndRangeAreTheSeedsAndTheIntervalHoldsTheMean) {
  const std::vector<tasks::EvaluationSummary> runs = {rate(500), rate(488), rate(498)};
  const SeedSummary s = summarize_seeds(runs);
  EXPECT_EQ(s.seeds, 3);
  EXPECT_NEAR(s.mean, (1.0 + 0.976 + 0.996) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 0.976);
  EXPECT_DOUBLE_EQ(s.max, 1.0);
  EXPECT_LT(s.lo, s.mean);
  EXPECT_GE(s.hi, s.mean - 0.005);
  // The seeds' spread widens the interval beyond one run's binomial chance.
  const SeedSummary one = summarize_seeds(std::vector<tasks::EvaluationSummary>{rate(493)});
  EXPECT_GT(s.hi - s.lo, one.hi - one.lo);
}

TEST(SeedStats, AllSuccessfulRunsStillCarryTheirEpisodesChance) {
  const SeedSummary s = summarize_seeds(std::vector<tasks::EvaluationSummary>{rate(500), rate(500)});
  EXPECT_DOUBLE_EQ(s.mean, 1.0);
  EXPECT_LT(s.lo, 1.0);
}

TEST(SeedStats, VerdictsNeedTheDifferencesIntervalToExcludeZero) {
  const tasks::EvaluationSummary baseline = rate(450);  // 90 %
  EXPECT_EQ(compare_seeds(std::vector<tasks::EvaluationSummary>{rate(495), rate(490), rate(497)}, baseline).verdict,
            "better");
  EXPECT_EQ(compare_seeds(std::vector<tasks::EvaluationSummary>{rate(300), rate(320), rate(310)}, baseline).verdict,
            "worse");
  EXPECT_EQ(compare_seeds(std::vector<tasks::EvaluationSummary>{rate(452), rate(447)}, baseline).verdict, "same");
  // One seed far above and one far below: the seed distribution decides "same", although each
  // run alone would be called better or worse.
  const SeedComparison split = compare_seeds(std::vector<tasks::EvaluationSummary>{rate(499), rate(380)}, baseline);
  EXPECT_EQ(split.verdict, "same");
  EXPECT_LT(split.lo, 0.0);
  EXPECT_GT(split.hi, 0.0);
}

TEST(SeedStats, TheSameInputsGiveTheSameIntervals) {
  const std::vector<tasks::EvaluationSummary> runs = {rate(470), rate(481), rate(466)};
  const SeedSummary a = summarize_seeds(runs), b = summarize_seeds(runs);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  const SeedComparison c = compare_seed_sets(runs, std::vector<tasks::EvaluationSummary>{rate(470)});
  const SeedComparison d = compare_seed_sets(runs, std::vector<tasks::EvaluationSummary>{rate(470)});
  EXPECT_EQ(c.lo, d.lo);
  EXPECT_EQ(c.hi, d.hi);
}

TEST(SeedStats, NoRunsOrARunWithoutEpisodesIsRefused) {
  EXPECT_THROW(summarize_seeds(std::vector<tasks::EvaluationSummary>{}), std::invalid_argument);
  EXPECT_THROW(summarize_seeds(std::vector<tasks::EvaluationSummary>{rate(0, 0)}), std::invalid_argument);
  EXPECT_THROW(compare_seeds(std::vector<tasks::EvaluationSummary>{rate(3, 5)}, rate(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace sslrl::app
