#pragma once
#include "edwards/core/state.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// Translational plus rotational kinetic energy, velocities relative to the streaming profile.
inline double kinetic_energy(const particle_state& s, const lees_edwards_box* box = nullptr) {
  double ke = 0.0;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    vec3 v = s.v.col(i);
    if (box) v.y() -= box->streaming_velocity(s.x(2, i));
    ke += 0.5 * (s.mass[i] * v.squaredNorm() + s.inertia[i] * s.w.col(i).squaredNorm());
  }
  return ke;
}

// p = (sum_i m v'_i^2 + tr sum_pairs r_ij F_ij) / (3 V), v' relative to the streaming profile.
inline double virial_pressure(const particle_state& s, const lees_edwards_box& box, const force_totals& t) {
  double kin = 0.0;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    vec3 v = s.v.col(i);
    v.y() -= box.streaming_velocity(s.x(2, i));
    kin += s.mass[i] * v.squaredNorm();
  }
  return (kin + t.virial.trace()) / (3.0 * box.volume());
}

}  // namespace edwards
