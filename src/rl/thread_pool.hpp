#pragma once
// A fixed set of worker threads for parallel episodes. parallel_for(n, fn) runs fn(task,
// worker) for every task in [0, n) and returns when all are done; the calling thread works
// too (as worker 0), so a pool of size 1 runs everything inline, with no thread at all.
// Tasks go to whichever worker is free, so results must depend on the task index only (the
// learners seed everything by episode index): that is what makes a run identical on any
// number of threads.
//
// Jobs can be short (a mini-batch's gradient: about 100 us), so a worker that has finished
// spins for up to kSpinWait before it sleeps, and so does the caller waiting for the last
// worker: waking a sleeping thread costs tens of microseconds in a VM.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace sslrl::rl {

// CPU time of the calling thread since it started, s.
double thread_cpu_seconds();

class ThreadPool {
 public:
  // threads <= 0 means std::thread::hardware_concurrency() (at least 1).
  explicit ThreadPool(int threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(threads_.size()) + 1; }

  // CPU time the pool's own threads (workers 1..size-1) have used since they started, s;
  // the calling thread's is its own (thread_cpu_seconds()).
  double worker_cpu_seconds() const;

  // If tasks throw, the exception of the lowest-numbered failing task is rethrown here, so
  // which error surfaces does not depend on scheduling. Tasks numbered above a known failure
  // are not started; those below it all run.
  template <class F>
  void parallel_for(int n, F&& fn) {
    using Fn = std::remove_reference_t<F>;
    run(n, const_cast<void*>(static_cast<const void*>(&fn)),
        [](void* ctx, int task, int worker) { (*static_cast<Fn*>(ctx))(task, worker); });
  }

 private:
  using Call = void (*)(void*, int, int);
  void run(int n, void* ctx, Call call);
  void work(int worker);
  void loop(int worker);

  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_cv_;
  std::condition_variable done_cv_;
  static constexpr std::chrono::microseconds kSpinWait{50};
  std::uint64_t generation_ = 0;  // bumped per parallel_for; workers wait for a change
  std::atomic<std::uint64_t> published_{0};  // generation_, readable without the mutex
  std::atomic<int> busy_{0};      // background workers still in the current job
  bool stop_ = false;
  // Current job (written by run() under the mutex before the generation bump).
  int n_ = 0;
  void* ctx_ = nullptr;
  Call call_ = nullptr;
  int next_ = 0;          // next task to hand out, under mutex_
  int failed_task_ = -1;  // lowest failing task so far
  std::exception_ptr error_;
};

}  // namespace sslrl::rl
