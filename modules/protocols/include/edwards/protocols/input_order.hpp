#pragma once
#include "edwards/geometry/spatial_order.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/snapshot.hpp"

namespace edwards {

// From this many grains on, `shear` and `fdt` put the packing they read into spatial order
// (spatial_order.hpp) before the run: a user's packing comes in the order it was made (a LAMMPS
// replica, a generator's), and at 12,800 grains that order ran 9 % slower than LAMMPS, which sorts
// its atoms, where the benchmark's sorted input ran 6 % faster. Below it everything is in cache and
// the order is left alone, so 200-grain runs are unchanged to the bit. Ids move with the grains:
// every output keyed by id reads the same; a restart continues in the order its checkpoint holds.
inline constexpr Eigen::Index spatial_order_min_grains = 4096;

inline io::loaded_packing in_spatial_order(io::loaded_packing start, io::run_metadata& meta) {
  const bool sort = start.state.n() >= spatial_order_min_grains;
  if (sort) reorder(start.state, spatial_order(start.state.x, start.box, 2.2 * start.state.max_radius()));
  meta.set("input_spatially_ordered", static_cast<std::int64_t>(sort));
  return start;
}

}  // namespace edwards
