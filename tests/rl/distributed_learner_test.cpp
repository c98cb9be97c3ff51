// The learner spread over ranks (Learner::set_group), with the ranks as threads of this
// process: the same protocol mpirun runs (tests/app/mpi_test.sh runs it under mpirun).

#include <gtest/gtest.h>

#include <barrier>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/group.hpp"
#include "rl/chain_env.hpp"
#include "rl/model_file.hpp"
#include "rl/q_learning.hpp"
#include "rl/td_value_iteration.hpp"

namespace sslrl::rl {
namespace {

// Ranks as threads: every collective call meets at a barrier, as MPI's do.
class ThreadRanks {
 public:
  explicit ThreadRanks(int size) : size_(size), slots_(static_cast<std::size_t>(size)), barrier_(size) {}

  class Rank final : public Group {
   public:
    Rank(ThreadRanks& all, int rank) : all_(&all), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return all_->size_; }
    std::vector<std::vector<std::uint8_t>> gather_to_root(std::vector<std::uint8_t> bytes) const override {
      all_->slots_[static_cast<std::size_t>(rank_)] = std::move(bytes);
      all_->barrier_.arrive_and_wait();
      std::vector<std::vector<std::uint8_t>> out;
      if (rank_ == 0) out = all_->slots_;
      all_->barrier_.arrive_and_wait();
      return out;
    }
    void broadcast(std::vector<std::uint8_t>& bytes) const override {
      if (rank_ == 0) all_->slots_[0] = bytes;
      all_->barrier_.arrive_and_wait();
      if (rank_ != 0) bytes = all_->slots_[0];
      all_->barrier_.arrive_and_wait();
    }

   private:
    ThreadRanks* all_;
    int rank_;
  };

  // Runs body(group) on `size` threads, one per rank; rethrows the lowest rank's exception.
  void run(const std::function<void(const Group&)>& body) {
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(size_));
    {
      std::vector<std::jthread> threads;
      for (int r = 0; r < size_; ++r) {
        threads.emplace_back([&, r] {
          const Rank me(*this, r);
          try {
            body(me);
          } catch (...) {
            errors[static_cast<std::size_t>(r)] = std::current_exception();
          }
        });
      }
    }
    for (const std::exception_ptr& e : errors) {
      if (e) std::rethrow_exception(e);
    }
  }

 private:
  int size_;
  std::vector<std::vector<std::uint8_t>> slots_;
  std::barrier<> barrier_;
};

LearnerConfig distributed_chain_config() {
  LearnerConfig c;
  c.gamma = 0.9;
  c.max_episodes = 120;
  c.episodes_per_round = 7;  // not a multiple of the rank counts
  c.replay_window = 400;
  c.test_episodes = 9;
  c.eval_every_episodes = 50;
  c.max_steps_per_episode = 60;
  c.threads = 2;
  c.seed = 11;
  return c;
}

// The network and evaluation rank 0 ends with, trained on `ranks` ranks (0: no group).
template <template <class> class Algo>
std::pair<std::uint64_t, EpisodeStats> train_on(int ranks, int outputs) {
  const ChainEnv env(7, 3, 40, 1.0);
  const MlpShape shape{.inputs = env.num_features(), .hidden = {6}, .outputs = outputs};
  if (ranks == 0) {
    Learner<ChainEnv, Algo<ChainEnv>> learner(env, distributed_chain_config(), Mlp(shape, 3));
    learner.train();
    return {model_hash(learner.mlp()), *learner.last_evaluation()};
  }
  std::pair<std::uint64_t, EpisodeStats> result;
  std::mutex m;
  ThreadRanks(ranks).run([&](const Group& g) {
    Learner<ChainEnv, Algo<ChainEnv>> learner(env, distributed_chain_config(), Mlp(shape, 3));
    learner.set_group(&g);
    std::vector<int> evaluations;
    Callbacks cb;
    cb.on_evaluation = [&](const EpisodeStats& s, const Mlp&) { evaluations.push_back(s.episodes); };
    learner.train(cb);
    const std::lock_guard lock(m);
    if (g.rank() == 0) {
      result = {model_hash(learner.mlp()), *learner.last_evaluation()};
      EXPECT_EQ(evaluations.size(), 3u);  // after 56, 105 and 120 episodes
    } else {
      EXPECT_TRUE(evaluations.empty()) << "only rank 0 runs the callbacks";
      // Every rank ends with rank 0's network.
      EXPECT_EQ(learner.episodes_done(), 120);
    }
  });
  return result;
}

TEST(DistributedLearner, TdValueIterationIsBitIdenticalOnAnyNumberOfRanks) {
  const auto alone = train_on<TdValueIterationAlgorithm>(0, 1);
  for (int ranks : {1, 2, 3}) {
    const auto spread = train_on<TdValueIterationAlgorithm>(ranks, 1);
    EXPECT_EQ(spread.first, alone.first) << ranks << " ranks";
    EXPECT_EQ(spread.second.successes(), alone.second.successes()) << ranks << " ranks";
    EXPECT_EQ(spread.second.episodes, alone.second.episodes) << ranks << " ranks";
    EXPECT_EQ(spread.second.sum_return, alone.second.sum_return) << ranks << " ranks";
  }
}

TEST(DistributedLearner, QLearningIsBitIdenticalOnAnyNumberOfRanks) {
  const auto alone = train_on<QLearningAlgorithm>(0, 3);
  for (int ranks : {2, 4}) {
    const auto spread = train_on<QLearningAlgorithm>(ranks, 3);
    EXPECT_EQ(spread.first, alone.first) << ranks << " ranks";
    EXPECT_EQ(spread.second.sum_steps, alone.second.sum_steps) << ranks << " ranks";
  }
}

TEST(DistributedLearner, RankZerosStopRequestStopsEveryRankAfterTheSameRound) {
  const ChainEnv env(7, 3, 40, 1.0);
  const MlpShape shape{.inputs = env.num_features(), .hidden = {6}, .outputs = 1};
  std::vector<std::int64_t> done(3, -1);
  ThreadRanks(3).run([&](const Group& g) {
    TdValueIteration<ChainEnv> learner(env, distributed_chain_config(), Mlp(shape, 3));
    learner.set_group(&g);
    int rounds = 0;
    Callbacks cb;
    cb.on_round = [&](const Progress&) { ++rounds; };
    // Only rank 0's answer counts: the others would stop at once.
    cb.stop_requested = [&] { return g.rank() != 0 || rounds >= 4; };
    const TrainReport r = learner.train(cb);
    EXPECT_TRUE(r.stopped_early);
    done[static_cast<std::size_t>(g.rank())] = learner.episodes_done();
  });
  EXPECT_EQ(done[0], 28);
  EXPECT_EQ(done[1], 28);
  EXPECT_EQ(done[2], 28);
}

// A sample sink survives the trip between ranks, its error included.
TEST(DistributedLearner, SampleSinkRoundTripsThroughBytes) {
  SampleSink a;
  a.reset(2, 3, true);
  a.push(std::vector<double>{1.0, 2.0}, std::vector<double>{0.5, 0.0, 0.0}, std::vector<double>{1.0, 0.0, 0.0});
  a.push(std::vector<double>{3.0, std::nan("")}, std::vector<double>{0.0, 0.25, 0.0}, std::vector<double>{0.0, 1.0, 0.0});
  ByteWriter w;
  a.write(w);
  SampleSink b;
  ByteReader r(w.bytes());
  b.read(r);
  EXPECT_TRUE(r.done());
  ASSERT_EQ(b.size(), 2);
  EXPECT_EQ(b.input(0)[1], 2.0);
  EXPECT_EQ(b.target(1)[1], 0.25);
  EXPECT_EQ(b.mask(1)[1], 1.0);
  EXPECT_FALSE(b.ok());
  EXPECT_EQ(b.error(), a.error());
  // A message cut short is refused, not read past its end.
  std::vector<std::uint8_t> cut(w.bytes().begin(), w.bytes().end() - 5);
  ByteReader rc(cut);
  SampleSink c;
  EXPECT_THROW(c.read(rc), std::runtime_error);
}

}  // namespace
}  // namespace sslrl::rl
