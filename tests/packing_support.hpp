#pragma once
// Packings for the experiments' end-to-end tests, prepared once per test binary.
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/packing.hpp"

namespace edwards::testing {

// A packing as `read_packing` would return it, prepared in memory.
inline io::loaded_packing prepared(const packing_parameters& pp) {
  auto pk = prepare_packing(pp);
  io::loaded_packing out;
  out.state = pk.state;
  out.box = pk.box;
  return out;
}

// 32 grains at 10 MPa (seed 5): small enough for a run of a few thousand steps per test.
inline const io::loaded_packing& small_packing() {
  static const io::loaded_packing p = [] {
    packing_parameters pp;
    pp.grains = 32;
    pp.seed = 5;
    return prepared(pp);
  }();
  return p;
}

}  // namespace edwards::testing
