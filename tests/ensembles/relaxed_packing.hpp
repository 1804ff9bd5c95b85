#pragma once
// A random packing relaxed to a local minimum of E at fixed volume: the sampler itself at
// T* = 1e-14, T_aux = 1 (theta = 1e-14, weights w_E = 1, w_B = 1e-14) is damped descent of E.
// At phi = 0.70 the result is jammed (z ~ 7-8) with overlaps of ~1% of a radius.
#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "random_packing.hpp"

namespace edwards::testing {

inline packing relaxed_packing(int n, double phi, std::uint64_t seed, double strain = 0.3, long steps = 10000) {
  auto p = random_packing(n, phi, seed, strain);
  auxiliary_langevin_parameters par;
  par.t_star = 1e-14;
  par.t_aux = 1.0;
  par.dt = 0.1;
  par.gamma = 0.2;
  auxiliary_langevin relax(p.state, p.box, auxiliary_field(), par);
  for (long k = 0; k < steps; ++k) relax.step();
  p.state = relax.state();
  p.state.v.setZero();
  return p;
}

}  // namespace edwards::testing
