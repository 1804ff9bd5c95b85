#pragma once
// Test packings: random sequential addition of non-overlapping grains at a low volume fraction,
// then every length (positions and box) scaled down to reach the target fraction, so there are
// many overlaps. Not mechanically stable; good enough for derivative checks and for samplers.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "edwards/core/rng.hpp"
#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards::testing {

struct packing {
  particle_state state;
  lees_edwards_box box;
};

// n grains, 50/50 radii 1 and 0.714 (paper_species), volume fraction phi, reproducible by seed.
inline packing random_packing(int n, double phi, std::uint64_t seed, double strain = 0.0) {
  packing p;
  p.state.species_table = paper_species();
  std::vector<int> types(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) types[static_cast<std::size_t>(i)] = i % 2;
  p.state.resize(types);
  double grain_volume = 0.0;
  for (Eigen::Index i = 0; i < p.state.n(); ++i) grain_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.state.radius[i], 3);
  const double phi0 = std::min(phi, 0.25);
  const double l0 = std::cbrt(grain_volume / phi0);
  const lees_edwards_box open(l0);
  const counter_rng rng(seed);
  for (Eigen::Index i = 0; i < p.state.n(); ++i) {
    bool placed = false;
    for (std::uint64_t attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const auto u = rng.uniform4(attempt, static_cast<std::uint64_t>(i), rng_stream::packing);
      const vec3 x(u.u[0] * l0, u.u[1] * l0, u.u[2] * l0);
      placed = true;
      for (Eigen::Index j = 0; j < i && placed; ++j) {
        const double sum = p.state.radius[i] + p.state.radius[j];
        if (open.minimum_image(vec3(x - p.state.x.col(j))).squaredNorm() < sum * sum) placed = false;
      }
      if (placed) p.state.x.col(i) = x;
    }
    if (!placed) throw std::runtime_error("random_packing: could not place a grain");
  }
  const double scale = std::cbrt(phi0 / phi);
  p.state.x *= scale;
  p.box = lees_edwards_box(l0 * scale, 0.0, strain);
  return p;
}

}  // namespace edwards::testing
