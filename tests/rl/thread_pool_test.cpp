#include "rl/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace sslrl::rl {
namespace {

TEST(ThreadPool, RunsEveryTaskExactlyOnceOnValidWorkers) {
  for (const int threads : {1, 2, 3, 5}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    std::vector<std::atomic<int>> hits(1000);
    std::atomic<int> bad_worker{0};
    pool.parallel_for(1000, [&](int task, int worker) {
      hits[static_cast<std::size_t>(task)].fetch_add(1);
      if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
    });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads << " threads";
    EXPECT_EQ(bad_worker.load(), 0);
  }
}

TEST(ThreadPool, SizeOneRunsInlineOnTheCallingThread) {
  ThreadPool pool(1);
  const auto caller = std::this_thread::get_id();
  bool same = true;
  pool.parallel_for(10, [&](int, int) { same = same && std::this_thread::get_id() == caller; });
  EXPECT_TRUE(same);
}

TEST(ThreadPool, UsesSeveralThreadsWhenTasksWait) {
  // Each task waits until two distinct threads have started a task, so one thread alone
  // would never finish; the deadline only keeps a broken pool from hanging the suite.
  ThreadPool pool(2);
  std::mutex m;
  std::set<std::thread::id> ids;
  pool.parallel_for(2, [&](int, int) {
    {
      std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < deadline) {
      std::lock_guard lock(m);
      if (ids.size() == 2) break;
    }
  });
  EXPECT_EQ(ids.size(), 2u);
}

TEST(ThreadPool, RethrowsTheExceptionOfTheLowestFailingTask) {
  for (int round = 0; round < 20; ++round) {
    ThreadPool pool(3);
    try {
      pool.parallel_for(50, [](int task, int) {
        if (task == 31 || task == 17 || task == 44) {
          throw std::runtime_error("task " + std::to_string(task));
        }
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 17");
    }
    // The pool stays usable after a failure.
    std::atomic<int> n{0};
    pool.parallel_for(10, [&](int, int) { n.fetch_add(1); });
    EXPECT_EQ(n.load(), 10);
  }
}

TEST(ThreadPool, IsReusableForManyShortJobs) {
  ThreadPool pool(3);
  long total = 0;
  std::vector<long> slots(7);
  for (int job = 0; job < 2000; ++job) {
    pool.parallel_for(7,
                      [&](int task, int) { slots[static_cast<std::size_t>(task)] = task + job; });
    for (const long s : slots) total += s;
  }
  // sum over jobs of (0+...+6 + 7 job) = 2000 * 21 + 7 * (1999 * 2000 / 2)
  EXPECT_EQ(total, 2000L * 21 + 7L * 1999 * 1000);
  pool.parallel_for(0, [](int, int) { FAIL(); });
}

}  // namespace
}  // namespace sslrl::rl
