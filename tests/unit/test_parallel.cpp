// parallel_for: every index once, results independent of the thread count, exceptions carried.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "edwards/core/parallel.hpp"

using namespace edwards;

TEST_CASE("parallel_for calls the body once per index, whatever the thread count") {
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<int> hits(n, 0);
      parallel_for(n, threads, [&](std::size_t i) { ++hits[i]; });
      for (std::size_t i = 0; i < n; ++i) CHECK(hits[i] == 1);
    }
  }
}

TEST_CASE("per-index results reduced in index order are bit-identical on 1 and 2 threads") {
  const std::size_t n = 37;
  auto run = [&](unsigned threads) {
    std::vector<double> slot(n);
    parallel_for(n, threads, [&](std::size_t i) {
      double s = 0.0;
      for (int k = 1; k < 2000; ++k) s += std::sin(double(i) * 0.1 + k) / k;
      slot[i] = s;
    });
    double total = 0.0;
    for (double v : slot) total += v;
    return total;
  };
  CHECK(run(1) == run(2));
}

TEST_CASE("parallel_for rethrows the first exception by block after all threads stopped") {
  std::atomic<int> done{0};
  CHECK_THROWS_AS(parallel_for(10, 2u,
                               [&](std::size_t i) {
                                 if (i == 7) throw std::runtime_error("seven");
                                 ++done;
                               }),
                  std::runtime_error);
  CHECK(done.load() >= 5);  // the other block ran to its end
}

TEST_CASE("thread count: explicit setting, range checked") {
  CHECK_THROWS_AS(set_thread_count(0), std::invalid_argument);
  set_thread_count(2);
  CHECK(thread_count() == 2);
}
