#include "rl/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace sslrl::rl {
namespace {

TEST(ReplayBuffer, StoresRowsVerbatimUntilFull) {
  ReplayBuffer b(4, 2, 1, false);
  b.add(std::vector<double>{1, 2}, std::vector<double>{0.5});
  b.add(std::vector<double>{3, 4}, std::vector<double>{0.25});
  EXPECT_EQ(b.size(), 2);
  EXPECT_EQ(b.total_added(), 2);
  ASSERT_EQ(b.inputs().rows(), 2);
  EXPECT_EQ(b.inputs()(1, 0), 3.0);
  EXPECT_EQ(b.inputs()(1, 1), 4.0);
  EXPECT_EQ(b.targets()(0, 0), 0.5);
  EXPECT_EQ(b.mask().size(), 0);
}

TEST(ReplayBuffer, KeepsOnlyTheLastCapacitySamples) {
  ReplayBuffer b(3, 1, 1, false);
  for (int i = 0; i < 8; ++i) {
    b.add(std::vector<double>{static_cast<double>(i)}, std::vector<double>{10.0 * i});
  }
  EXPECT_EQ(b.size(), 3);
  EXPECT_EQ(b.total_added(), 8);
  std::set<double> kept;
  for (int r = 0; r < 3; ++r) {
    kept.insert(b.inputs()(r, 0));
    EXPECT_EQ(b.targets()(r, 0), 10.0 * b.inputs()(r, 0));  // rows stay paired
  }
  EXPECT_EQ(kept, (std::set<double>{5, 6, 7}));
  b.clear();
  EXPECT_EQ(b.size(), 0);
}

TEST(ReplayBuffer, MaskedBufferKeepsTheMaskWithItsSample) {
  ReplayBuffer b(2, 1, 3, true);
  b.add(std::vector<double>{1}, std::vector<double>{0, 7, 0}, std::vector<double>{0, 1, 0});
  ASSERT_EQ(b.mask().rows(), 1);
  EXPECT_EQ(b.mask()(0, 1), 1.0);
  EXPECT_EQ(b.mask()(0, 0), 0.0);
  EXPECT_THROW(b.add(std::vector<double>{1}, std::vector<double>{0, 7, 0}), std::invalid_argument);
}

TEST(ReplayBuffer, RejectsWrongWidthsAndSizes) {
  EXPECT_THROW(ReplayBuffer(0, 1, 1, false), std::invalid_argument);
  ReplayBuffer b(2, 2, 1, false);
  EXPECT_THROW(b.add(std::vector<double>{1}, std::vector<double>{0}), std::invalid_argument);
  EXPECT_THROW(b.add(std::vector<double>{1, 2}, std::vector<double>{0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace sslrl::rl
