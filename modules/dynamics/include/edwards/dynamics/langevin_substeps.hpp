#pragma once
#include <cmath>
#include <cstdint>

#include "edwards/core/rng.hpp"
#include "edwards/core/state.hpp"

namespace edwards::langevin {

// The pieces of splitting integrators for underdamped Langevin dynamics (Leimkuhler & Matthews):
// B = kick, A = drift, O = exact Ornstein-Uhlenbeck velocity update. BAOAB is
// kick(h/2) drift(h/2) thermostat(h) drift(h/2) [forces] kick(h/2). Translation only.

// B: v += h f / m.
inline void kick(particle_state& s, double h) {
  for (Eigen::Index i = 0; i < s.n(); ++i) s.v.col(i) += (h / s.mass[i]) * s.f.col(i);
}

// A: x += h v. No wrapping: the caller wraps once per step (minimum images do not need it).
inline void drift(particle_state& s, double h) { s.x.noalias() += h * s.v; }

// O: v <- c v + sqrt((1 - c^2) kT / m) xi, c = exp(-gamma h), the exact solution over h of
// dv = -gamma v dt + sqrt(2 gamma kT / m) dW. gamma is per unit mass. The normals come from
// (seed, step, grain id, rng_stream::langevin), so the result does not depend on loop order; they
// are the ziggurat's (counter_rng::ziggurat_normal3), the cheap draw for this every-step loop.
inline void thermostat(particle_state& s, double gamma, double kT, double h, const counter_rng& rng,
                       std::uint64_t step) {
  const double c = std::exp(-gamma * h);
  // 1 - c^2 as -expm1(-2 gamma h): no cancellation for tiny gamma h.
  const double noise = std::sqrt(-std::expm1(-2.0 * gamma * h) * kT);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto z = rng.ziggurat_normal3(step, static_cast<std::uint64_t>(s.id[static_cast<std::size_t>(i)]), rng_stream::langevin);
    const double sigma = noise / std::sqrt(s.mass[i]);
    s.v.col(i) = c * s.v.col(i) + sigma * vec3(z.z[0], z.z[1], z.z[2]);
  }
}

// Maxwell-Boltzmann velocities at kT (stream rng_stream::velocities, keyed by `key` and grain id).
// The total momentum is left as drawn: the Langevin bath does not conserve it anyway.
inline void maxwell_velocities(particle_state& s, double kT, const counter_rng& rng, std::uint64_t key) {
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto z = rng.normal4(key, static_cast<std::uint64_t>(s.id[static_cast<std::size_t>(i)]), rng_stream::velocities);
    s.v.col(i) = std::sqrt(kT / s.mass[i]) * vec3(z.z[0], z.z[1], z.z[2]);
  }
}

}  // namespace edwards::langevin
