#pragma once
// A small pool of threads for short parallel loops: run(n, fn) calls fn(i, t) once for every i
// in [0, n), on thread t (0 is the caller), each thread taking the next i not yet taken (so its
// own i increase). Which thread runs which i varies from run to run: a caller must let t choose
// nothing but a work area, and reduce the results in index order.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace otvec::detail {

class ParallelFor {
public:
  using Body = std::function<void(int, int)>;

  explicit ParallelFor(int threads = 1) : wanted_(std::max(1, threads)) {}
  ~ParallelFor() { stop(); }
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  // The pool's thread count (1: the caller alone); the workers start at the first run().
  int threads() const { return wanted_; }

  void run(int n, const Body& fn) {
    const int T = threads();
    if (T == 1 || n <= 1) {
      for (int i = 0; i < n; ++i) fn(i, 0);
      return;
    }
    if (workers_.empty()) {
      stop_ = false;
      const uint64_t now = generation_.load();
      for (int t = 1; t < T; ++t) workers_.emplace_back([this, t, now] { work(t, now); });
    }
    fn_ = &fn;
    n_ = n;
    error_ = nullptr;
    next_.store(0, std::memory_order_relaxed);
    pending_.store(T - 1);
    generation_.fetch_add(1);
    generation_.notify_all();
    share(0);
    spin_while([&] { return pending_.load(std::memory_order_relaxed) != 0; });
    for (int p = pending_.load(); p != 0; p = pending_.load()) pending_.wait(p);
    if (error_) std::rethrow_exception(error_);
  }

private:
  // Spins while busy() holds, for at most kSpin, before the caller sleeps on a futex: the next
  // loop, or the other threads' share of this one, usually comes sooner, and on this project's
  // virtualized machines a sleep and a wake-up cost some tens of microseconds each. It yields
  // now and then, so that spinning threads do not starve working ones when there are more
  // threads than cores (tests run side by side: without it the suite took three times as long).
  template <class Busy>
  static void spin_while(Busy&& busy) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int i = 1; busy(); ++i)
      if (i % 256 == 0) {
        if (std::chrono::steady_clock::now() > until) return;
        std::this_thread::yield();  // a thread of an oversubscribed machine lets the others run
      }
  }
  static constexpr std::chrono::microseconds kSpin{1000};

  // Takes indices one at a time: the tasks of a loop differ in cost (a simulation stopped at its
  // first edge beside one planned in full), and a fixed split left one thread idle at the end.
  void share(int t) {
    try {
      for (int i = take(); i < n_; i = take()) (*fn_)(i, t);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }

  int take() { return next_.fetch_add(1, std::memory_order_relaxed); }

  void work(int t, uint64_t seen) {
    for (;;) {
      spin_while([&] { return generation_.load(std::memory_order_relaxed) == seen; });
      generation_.wait(seen);
      seen = generation_.load();
      if (stop_) return;
      share(t);
      if (pending_.fetch_sub(1) == 1) pending_.notify_one();
    }
  }

  void stop() {
    if (workers_.empty()) return;
    stop_ = true;
    generation_.fetch_add(1);
    generation_.notify_all();
    for (std::thread& w : workers_) w.join();
    workers_.clear();
  }

  int wanted_ = 1;
  std::vector<std::thread> workers_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  alignas(64) std::atomic<int> next_{0};  // the next index to take (on its own cache line)
  std::atomic<bool> stop_{false};
  const Body* fn_ = nullptr;
  int n_ = 0;
  std::exception_ptr error_;
  std::mutex error_mutex_;
};

} // namespace otvec::detail
