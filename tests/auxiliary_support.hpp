#pragma once
// The 32-grain packing and the synthetic shear reference the scaled-down Edwards experiments
// (tests/experiments_anneal, tests/experiments_population) run on.
#include <doctest/doctest.h>

#include <vector>

#include "edwards/core/rng.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/anneal.hpp"
#include "edwards/protocols/packing.hpp"

namespace edwards::testing {

// A jammed 32-grain packing (phi = 0.70: well above jamming, so the small cell cannot unjam when
// the Edwards measure at high T* favours open configurations).
inline io::loaded_packing auxiliary_packing() {
  packing_parameters pp;
  pp.grains = 32;
  pp.target_fraction = 0.70;
  pp.seed = 3;
  auto pk = prepare_packing(pp);
  REQUIRE(pk.report.converged);
  io::loaded_packing start;
  start.state = pk.state;
  start.box = pk.box;
  return start;
}

// Energy samples standing in for the shear run: normal around E0 with sd E0 / 10.
inline shear_reference synthetic_reference(double e0) {
  const counter_rng rng(11);
  std::vector<double> e;
  for (std::uint64_t i = 0; e.size() < 400; ++i)
    for (double z : rng.normal4(0, i, 0).z) e.push_back(e0 * (1.0 + 0.1 * z));
  return make_shear_reference(e, {}, 10);
}

}  // namespace edwards::testing
