#pragma once
// A small prepared packing shared by the engine tests (prepared once per test binary).
#include "edwards/core/rng.hpp"
#include "edwards/protocols/packing.hpp"

namespace edwards::testing {

inline const packing& small_packing(int grains = 64, double pressure = 3.45e-4) {
  static const packing p = [&] {
    packing_parameters pp;
    pp.grains = grains;
    pp.target_pressure = pressure;
    pp.seed = 7;
    return prepare_packing(pp);
  }();
  return p;
}

// The packing tiled c^3 times (a periodic packing tiles space), in a box sheared at rate 1e-3,
// with random velocities and spins so that the tiles differ and every part of the law works.
inline particle_state tiled(const packing& pk, int c, lees_edwards_box& box) {
  const auto n = pk.state.n();
  std::vector<int> types;
  for (int k = 0; k < c * c * c; ++k) types.insert(types.end(), pk.state.type.begin(), pk.state.type.end());
  particle_state s;
  s.species_table = pk.state.species_table;
  s.resize(types);
  const double l = pk.box.length();
  Eigen::Index at = 0;
  for (int a = 0; a < c; ++a)
    for (int b = 0; b < c; ++b)
      for (int e = 0; e < c; ++e)
        for (Eigen::Index i = 0; i < n; ++i) s.x.col(at++) = pk.state.x.col(i) + l * vec3(a, b, e);
  box = lees_edwards_box(c * l, 1e-3, 0.0);
  const counter_rng rng(11);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto v = rng.normal4(0, static_cast<std::uint64_t>(i), 0);
    const auto w = rng.normal4(1, static_cast<std::uint64_t>(i), 0);
    s.v.col(i) = 1e-3 * vec3(v.z[0], v.z[1], v.z[2]);
    s.v(1, i) += box.streaming_velocity(s.x(2, i));
    s.w.col(i) = 1e-3 * vec3(w.z[0], w.z[1], w.z[2]);
  }
  return s;
}

}  // namespace edwards::testing
