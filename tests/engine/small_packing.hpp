#pragma once
// A small prepared packing shared by the engine tests (prepared once per test binary).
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

}  // namespace edwards::testing
