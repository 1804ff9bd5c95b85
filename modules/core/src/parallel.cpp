#include "edwards/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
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

void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& body) {
  const std::size_t t_count = std::min<std::size_t>(std::max(1u, threads), n);
  if (t_count <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  // One exception slot per index block; the first (by block) is rethrown.
  std::vector<std::exception_ptr> errors(t_count);
  auto run_block = [&](std::size_t t) {
    const std::size_t begin = t * n / t_count, end = (t + 1) * n / t_count;
    try {
      for (std::size_t i = begin; i < end; ++i) body(i);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t_count - 1);
  for (std::size_t t = 1; t < t_count; ++t) pool.emplace_back(run_block, t);
  run_block(0);
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace edwards
