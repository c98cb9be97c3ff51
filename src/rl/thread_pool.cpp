#include "rl/thread_pool.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <ctime>

#include <pthread.h>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace sslrl::rl {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins until done() or `limit` has passed; returns done().
template <class Done>
bool spin_until(Done&& done, std::chrono::microseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
      cpu_relax();
    }
    if (std::chrono::steady_clock::now() >= end) return done();
  }
}

}  // namespace

namespace {
double clock_seconds(clockid_t clock) {
  timespec ts{};
  if (clock_gettime(clock, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

double thread_cpu_seconds() { return clock_seconds(CLOCK_THREAD_CPUTIME_ID); }

double ThreadPool::worker_cpu_seconds() const {
  double sum = 0.0;
  for (const std::thread& t : threads_) {
    clockid_t clock{};
    if (pthread_getcpuclockid(const_cast<std::thread&>(t).native_handle(), &clock) == 0) sum += clock_seconds(clock);
  }
  return sum;
}

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Eigen's note on multi-threaded use: initialise its static state before threads start.
  Eigen::initParallel();
  threads_.reserve(static_cast<std::size_t>(threads - 1));
  for (int w = 1; w < threads; ++w) threads_.emplace_back([this, w] { loop(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void ThreadPool::run(int n, void* ctx, Call call) {
  if (n <= 0) return;
  {
    std::lock_guard lock(mutex_);
    n_ = n;
    ctx_ = ctx;
    call_ = call;
    next_ = 0;
    failed_task_ = -1;
    error_ = nullptr;
    busy_.store(static_cast<int>(threads_.size()));
    ++generation_;
    published_.store(generation_, std::memory_order_release);
  }
  start_cv_.notify_all();
  work(0);
  std::exception_ptr error;
  spin_until([this] { return busy_.load(std::memory_order_acquire) == 0; }, kSpinWait);
  {
    std::unique_lock lock(mutex_);
    done_cv_.wait(lock, [this] { return busy_.load() == 0; });
    error = error_;
    error_ = nullptr;
    ctx_ = nullptr;
    call_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

void ThreadPool::work(int worker) {
  for (;;) {
    int task;
    {
      // Tasks are coarse (whole episodes), so a mutex per hand-out costs nothing measurable.
      std::lock_guard lock(mutex_);
      // After a failure only lower-numbered tasks still matter: they could fail too, and the
      // lowest failure is the one reported.
      if (next_ >= n_ || (failed_task_ >= 0 && next_ > failed_task_)) return;
      task = next_++;
    }
    try {
      call_(ctx_, task, worker);
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (failed_task_ < 0 || task < failed_task_) {
        failed_task_ = task;
        error_ = std::current_exception();
      }
    }
  }
}

void ThreadPool::loop(int worker) {
  std::uint64_t seen = 0;
  for (;;) {
    // A next job often follows within microseconds: look for it before going to sleep.
    spin_until([&] { return published_.load(std::memory_order_acquire) != seen; }, kSpinWait);
    {
      std::unique_lock lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    work(worker);
    {
      std::lock_guard lock(mutex_);
      busy_.fetch_sub(1, std::memory_order_release);
    }
    done_cv_.notify_one();
  }
}

}  // namespace sslrl::rl
