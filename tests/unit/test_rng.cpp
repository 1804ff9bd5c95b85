// counter_rng::ziggurat_normal3, the Langevin thermostat's draw: a pure function of its key, and
// standard normal (moments, the binned distribution, the tail the ziggurat samples apart, no
// correlation between the three components or with the next step's).
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "edwards/core/rng.hpp"

using namespace edwards;

TEST_CASE("ziggurat_normal3 is a pure function of (seed, step, grain, stream)") {
  const counter_rng a(7), b(7), c(8);
  const auto z = a.ziggurat_normal3(3, 11, 2);
  const auto same = b.ziggurat_normal3(3, 11, 2);
  for (int k = 0; k < 3; ++k) CHECK(z.z[k] == same.z[k]);
  // Any other key component gives other numbers.
  for (const auto& other : {c.ziggurat_normal3(3, 11, 2), a.ziggurat_normal3(4, 11, 2), a.ziggurat_normal3(3, 12, 2),
                            a.ziggurat_normal3(3, 11, 3)})
    CHECK(other.z[0] != z.z[0]);
}

TEST_CASE("ziggurat_normal3 draws standard normals") {
  const counter_rng rng(2026);
  constexpr std::uint64_t grains = 1000, steps = 700;  // 2.1e6 normals
  double sum = 0, sum2 = 0, sum4 = 0, c01 = 0, c12 = 0, c_step = 0;
  double n = 0, tail = 0, far_tail = 0;
  // 40 bins of equal probability under the normal law.
  constexpr int bins = 40;
  std::array<double, bins> count{};
  const auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (std::uint64_t g = 0; g < grains; ++g) {
    double previous = 0;
    for (std::uint64_t s = 0; s < steps; ++s) {
      const auto t = rng.ziggurat_normal3(s, g, 2);
      c01 += t.z[0] * t.z[1];
      c12 += t.z[1] * t.z[2];
      if (s > 0) c_step += previous * t.z[0];
      previous = t.z[2];
      for (double z : t.z) {
        sum += z;
        sum2 += z * z;
        sum4 += z * z * z * z;
        n += 1;
        // The ziggurat's base strip ends at r = 3.4426...: beyond it the tail is sampled apart.
        if (std::abs(z) > 3.5) tail += 1;
        if (std::abs(z) > 4.5) far_tail += 1;
        const int bin = std::min(bins - 1, static_cast<int>(phi(z) * bins));
        count[static_cast<std::size_t>(bin)] += 1;
      }
    }
  }
  const double mean = sum / n, var = sum2 / n, m4 = sum4 / n;
  CHECK(std::abs(mean) < 4.0 / std::sqrt(n));
  CHECK(std::abs(var - 1.0) < 4.0 * std::sqrt(2.0 / n));
  CHECK(std::abs(m4 - 3.0) < 4.0 * std::sqrt(96.0 / n));
  const double pairs = n / 3.0;
  CHECK(std::abs(c01 / pairs) < 4.0 / std::sqrt(pairs));
  CHECK(std::abs(c12 / pairs) < 4.0 / std::sqrt(pairs));
  CHECK(std::abs(c_step / (pairs - grains)) < 4.0 / std::sqrt(pairs - grains));
  // Chi-square over the 40 bins, 39 degrees of freedom: p = 1e-4 at about 80.
  double chi2 = 0;
  for (double k : count) chi2 += (k - n / bins) * (k - n / bins) / (n / bins);
  CHECK(chi2 < 80.0);
  const double p_tail = 2.0 * (1.0 - phi(3.5)), p_far = 2.0 * (1.0 - phi(4.5));
  CHECK(std::abs(tail - n * p_tail) < 5.0 * std::sqrt(n * p_tail));
  CHECK(std::abs(far_tail - n * p_far) < 5.0 * std::sqrt(n * p_far) + 1.0);
  MESSAGE("mean ", mean, " var ", var, " m4 ", m4, " chi2 ", chi2, " tail ", tail, " / ", n * p_tail, " far ", far_tail,
          " / ", n * p_far);
}
