#include "edwards/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace edwards {

namespace {

std::atomic<unsigned> configured{0};  // 0: not set, use the environment or the hardware

unsigned from_environment() {
  const char* env = std::getenv("EDWARDS_THREADS");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (end == env || *end != '\0' || v < 1 || v > 1024)
    throw std::invalid_argument(std::string("EDWARDS_THREADS = '") + env + "' is out of range; accepted: an integer in [1, 1024]");
  return static_cast<unsigned>(v);
}

// Workers kept between calls: starting threads costs 20-100 us (more on a loaded machine) and the
// contact loop of 10^4 grains calls parallel_for twice a step of ~1 ms. One call at a time: a
// nested call (from a body) or a concurrent one (from another thread) finds the pool busy and
// starts threads of its own, as every call did before.
//
// Hand-over: a job is published by bumping an atomic generation; an idle worker spins on it for
// up to spin_limit before it sleeps on the condition variable, and the caller spins the same way
// on the count of blocks still running. Waking a sleeping thread costs tens to hundreds of
// microseconds on a virtual machine (an inter-processor interrupt to a halted vCPU), which the
// contact loop's two calls per step paid every step: with sleeping hand-overs alone, two threads
// ran a 10,648-grain shear 1.04 times faster than one. The spin is bounded, so a pool left idle
// costs nothing after it. Which block runs where is unchanged: results do not depend on it.
thread_local bool in_worker = false;

constexpr auto spin_limit = std::chrono::microseconds(200);

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins until done() or spin_limit has passed; true if done() held.
template <class Done>
bool spin_until(Done done) {
  const auto until = std::chrono::steady_clock::now() + spin_limit;
  for (unsigned k = 0;; ++k) {
    if (done()) return true;
    cpu_relax();
    if ((k & 63u) == 63u && std::chrono::steady_clock::now() > until) return done();
  }
}

class worker_pool {
 public:
  ~worker_pool() {
    {
      const std::lock_guard lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

  // Runs block(t) for t in [1, blocks) on workers and block(0) here; false if the pool is busy.
  // block must not throw (parallel_for's blocks catch everything).
  bool run(std::size_t blocks, const std::function<void(std::size_t)>& block) {
    bool expected = false;
    if (in_worker || !busy_.compare_exchange_strong(expected, true)) return false;
    {
      const std::lock_guard lock(m_);
      while (workers_.size() + 1 < blocks) {
        const std::size_t index = workers_.size() + 1;
        workers_.emplace_back([this, index, seen = generation_.load()] { work(index, seen); });
      }
      job_ = &block;
      blocks_ = blocks;
      pending_.store(blocks - 1, std::memory_order_relaxed);
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    block(0);
    if (!spin_until([&] { return pending_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock lock(m_);
      done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
    }
    {
      const std::lock_guard lock(m_);
      job_ = nullptr;
    }
    busy_ = false;
    return true;
  }

 private:
  void work(std::size_t index, std::uint64_t seen) {
    in_worker = true;
    for (;;) {
      const auto published = [&] { return stop_.load(std::memory_order_acquire) || generation_.load(std::memory_order_acquire) != seen; };
      if (!spin_until(published)) {
        std::unique_lock lock(m_);
        wake_.wait(lock, [&] { return stop_ || generation_.load(std::memory_order_acquire) != seen; });
      }
      const std::function<void(std::size_t)>* job = nullptr;
      std::size_t blocks = 0;
      {
        const std::lock_guard lock(m_);
        if (stop_) return;
        seen = generation_.load(std::memory_order_acquire);
        job = job_;
        blocks = blocks_;
      }
      if (index >= blocks || job == nullptr) continue;
      (*job)(index);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        const std::lock_guard lock(m_);
        done_.notify_one();
      }
    }
  }

  std::atomic<bool> busy_{false};
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t blocks_ = 0;
  std::atomic<std::size_t> pending_{0};
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<bool> stop_{false};  // set under m_ (the sleepers' predicate), read by the spinners too
};

worker_pool& pool() {
  static worker_pool p;
  return p;
}

}  // namespace

void set_thread_count(unsigned threads) {
  if (threads < 1 || threads > 1024)
    throw std::invalid_argument("threads = " + std::to_string(threads) + " is out of range; accepted: [1, 1024]");
  configured = threads;
}

unsigned thread_count() {
  if (const unsigned c = configured.load(); c > 0) return c;
  if (const unsigned e = from_environment(); e > 0) return e;
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body) { parallel_for(n, thread_count(), body); }

namespace {

// Runs share(t) for t in [0, t_count) on the kept workers (or threads of its own when they are busy).
void run_shares(std::size_t t_count, const std::function<void(std::size_t)>& share) {
  if (pool().run(t_count, share)) return;
  std::vector<std::thread> threads_here;
  threads_here.reserve(t_count - 1);
  for (std::size_t t = 1; t < t_count; ++t) threads_here.emplace_back(share, t);
  share(0);
  for (auto& th : threads_here) th.join();
}

}  // namespace

void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body) {
  const std::size_t t_count = std::min<std::size_t>(std::max(1u, threads), n);
  if (t_count <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  // One exception slot per index block; the first (by block) is rethrown.
  std::vector<std::exception_ptr> errors(t_count);
  run_shares(t_count, [&](std::size_t t) {
    const std::size_t begin = t * n / t_count, end = (t + 1) * n / t_count;
    try {
      for (std::size_t i = begin; i < end; ++i) body(i);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void parallel_for_uneven(std::size_t n, const std::function<void(std::size_t)>& body) {
  parallel_for_uneven(n, thread_count(), body);
}

void parallel_for_uneven(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body) {
  const std::size_t t_count = std::min<std::size_t>(std::max(1u, threads), n);
  if (t_count <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  // Thread t runs index t first (always), then takes the indices from t_count up, in increasing
  // order, one at a time. After a body throws no new index is handed out; every index below it was
  // handed out before and runs to its end, so the smallest index that throws is the one rethrown,
  // whatever the timing.
  std::atomic<std::size_t> next{t_count};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(t_count);
  std::vector<std::size_t> failed_at(t_count, n);
  run_shares(t_count, [&](std::size_t t) {
    for (std::size_t i = t; i < n; i = next++) {
      if (i != t && failed.load(std::memory_order_relaxed)) return;
      try {
        body(i);
      } catch (...) {
        errors[t] = std::current_exception();
        failed_at[t] = i;
        failed = true;
        return;
      }
    }
  });
  const auto first = std::min_element(failed_at.begin(), failed_at.end());
  if (*first < n) std::rethrow_exception(errors[static_cast<std::size_t>(first - failed_at.begin())]);
}

}  // namespace edwards
