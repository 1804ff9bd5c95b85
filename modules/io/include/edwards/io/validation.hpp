#pragma once
#include <cstddef>
#include <limits>
#include <string>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards::io {

// What a reader accepts. Every packing read from a file passes validate_packing.
struct validation_options {
  // A pair whose overlap R_i + R_j - d exceeds this fraction of the smaller radius is refused
  // (a mistaken unit or a corrupted file, not a packing). Infinity disables the check. Not
  // tighter: frictional shear at fixed volume legitimately reaches 0.2 (docs/reliability.md).
  double max_overlap_fraction = 0.5;
  // Positions may lie outside [0, L) by this fraction of L (rounding in other tools' output).
  double position_tolerance = 1e-9;
  // Guards allocations against a damaged header claiming billions of grains.
  std::size_t max_grains = 50'000'000;
};

// Checks a state and box for consistency and physical sense: box finite, positive, grains
// 1..max_grains, all per-grain arrays of length N, species radius in (0, L/2), mass and inertia
// positive and finite, types in range, per-grain radius/mass equal to their species, ids unique,
// positions, velocities and angular velocities finite, positions inside the box, overlaps
// bounded. Throws io_error(source, field, ...) naming the first offending field and value.
void validate_packing(const particle_state& s, const lees_edwards_box& box, const std::string& source,
                      const validation_options& opt = {});

}  // namespace edwards::io
