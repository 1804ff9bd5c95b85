#pragma once
// Shared by the io tests: a random but valid packing, and a scratch directory removed afterwards.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "edwards/core/rng.hpp"
#include "edwards/core/species.hpp"
#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "../test_support.hpp"  // relative: the fuzz targets include this file too

namespace edwards::io::test {

using edwards::testing::scratch_dir;

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// n grains of the paper's two species on a jittered simple-cubic lattice (spacing 2.5 > 2 R_large,
// jitter +-0.2: no overlaps), random velocities, spins and image flags, ids shuffled.
inline particle_state random_state(int n, std::uint64_t seed, double& length) {
  const counter_rng rng(seed);
  int side = 1;
  while (side * side * side < n) ++side;
  length = 2.5 * side;
  particle_state s;
  s.species_table = paper_species();
  std::vector<int> types(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) types[static_cast<std::size_t>(i)] = i % 2;
  s.resize(types);
  for (int i = 0; i < n; ++i) {
    const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), 1);
    const auto z = rng.normal4(0, static_cast<std::uint64_t>(i), 2);
    const auto z2 = rng.normal4(0, static_cast<std::uint64_t>(i), 3);
    const int a = i % side, b = (i / side) % side, c = i / (side * side);
    s.x.col(i) = vec3(2.5 * (a + 0.5) + 0.4 * (u.u[0] - 0.5), 2.5 * (b + 0.5) + 0.4 * (u.u[1] - 0.5),
                      2.5 * (c + 0.5) + 0.4 * (u.u[2] - 0.5));
    s.v.col(i) = vec3(z.z[0], z.z[1], z.z[2]);
    s.w.col(i) = vec3(z2.z[0], z2.z[1], z2.z[2]) * 1e-3;
    s.image.col(i) = Eigen::Vector3i(static_cast<int>(u.u[3] * 7) - 3, i % 3 - 1, -(i % 5));
    s.id[static_cast<std::size_t>(i)] = 1000 + (static_cast<std::int64_t>(i) * 37) % n;  // a permutation
  }
  return s;
}

}  // namespace edwards::io::test
