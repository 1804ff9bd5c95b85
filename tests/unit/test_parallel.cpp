// parallel_for: every index once, results independent of the thread count, exceptions carried.
#include <doctest/doctest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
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

TEST_CASE("parallel_for_uneven: every index once, the smallest index's exception, every index below it ran") {
  for (unsigned threads : {1u, 2u, 3u})
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
      std::vector<int> hits(n, 0);
      parallel_for_uneven(n, threads, [&](std::size_t i) { ++hits[i]; });
      CHECK(std::count(hits.begin(), hits.end(), 1) == static_cast<long>(n));
    }
  for (int round = 0; round < 20; ++round) {
    std::vector<std::atomic<int>> ran(10);
    try {
      parallel_for_uneven(10, 2u, [&](std::size_t i) {
        ++ran[i];
        if (i == 3) throw std::runtime_error("three");
        if (i == 7) throw std::runtime_error("seven");
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "three");
    }
    for (std::size_t i = 0; i <= 3; ++i) CHECK(ran[i].load() == 1);
    for (const auto& r : ran) CHECK(r.load() <= 1);
  }
}

TEST_CASE("parallel_for_uneven hands an index to whichever thread is free, not to one fixed in advance") {
  // Index 0 waits until 1, 2 and 3 are done. With indices fixed in contiguous blocks (0 and 1 on
  // one thread, as parallel_for has them) it would wait for its own thread; handed out one by one,
  // the other thread takes 1, 2 and 3. The wait is bounded so that a failure fails instead of hanging.
  std::atomic<int> others{0};
  bool waited = false;
  parallel_for_uneven(4, 2u, [&](std::size_t i) {
    if (i > 0) {
      ++others;
      return;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (others.load() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    waited = others.load() == 3;
  });
  CHECK(waited);
}

TEST_CASE("thread count: explicit setting, range checked") {
  CHECK_THROWS_AS(set_thread_count(0), std::invalid_argument);
  set_thread_count(2);
  CHECK(thread_count() == 2);
}

TEST_CASE("the kept workers: many calls in a row, nested calls, calls from two threads at once") {
  // Many short calls reuse the same workers (every index still exactly once).
  for (int round = 0; round < 200; ++round) {
    std::vector<int> hits(7, 0);
    parallel_for(hits.size(), 3u, [&](std::size_t i) { ++hits[i]; });
    REQUIRE(std::count(hits.begin(), hits.end(), 1) == 7);
  }
  // A body that calls parallel_for finds the workers busy and starts threads of its own.
  std::vector<std::vector<int>> nested(4, std::vector<int>(5, 0));
  parallel_for(nested.size(), 2u, [&](std::size_t i) { parallel_for(5, 2u, [&](std::size_t j) { ++nested[i][j]; }); });
  for (const auto& row : nested) CHECK(std::count(row.begin(), row.end(), 1) == 5);
  // Two outside threads at once: one gets the workers, the other its own threads.
  std::vector<int> a(1000, 0), b(1000, 0);
  std::thread other([&] {
    for (int r = 0; r < 20; ++r) parallel_for(a.size(), 2u, [&](std::size_t i) { ++a[i]; });
  });
  for (int r = 0; r < 20; ++r) parallel_for(b.size(), 2u, [&](std::size_t i) { ++b[i]; });
  other.join();
  CHECK(std::count(a.begin(), a.end(), 20) == 1000);
  CHECK(std::count(b.begin(), b.end(), 20) == 1000);
}
