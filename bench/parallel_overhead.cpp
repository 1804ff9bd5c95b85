// parallel_overhead: the round trip of one parallel_for(2, 2, ...) call with an (almost) empty
// body, averaged over 2,000 calls, three times: what the contact loop pays twice a step for its
// threads (docs/performance.md, "Threads in one run").
#include <chrono>
#include <cstdio>

#include "edwards/core/parallel.hpp"

int main() {
  volatile double sink = 0.0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 2000; ++k)
      edwards::parallel_for(2, 2u, [&](std::size_t i) { sink = sink + static_cast<double>(i); });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("parallel_for(2, 2) round trip: %.1f us\n", 1e6 * s / 2000);
  }
  return 0;
}
