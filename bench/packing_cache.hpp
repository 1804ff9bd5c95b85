#pragma once
#include <string>

#include "edwards/protocols/packing.hpp"

namespace edwards::bench {

// How a benchmark packing is made: the paper's mixture at 10 MPa (prepare_packing's pressure
// servo), or compression to a volume fraction. Large packings are prepared as a smaller one
// replicated `replicas` times along each axis (a periodic packing tiles space, so the copy is
// just as stable and at the same pressure): the servo converges slowly for 10^4 grains.
struct packing_recipe {
  int grains = 200;    // of the prepared packing, before replication
  int replicas = 1;    // per axis: grains * replicas^3 in all
  double pressure = 3.45e-4;  // 10 MPa for glass
  double fraction = 0.0;      // > 0: target_fraction mode instead of the pressure servo
  std::uint64_t seed = 1;
};

// The cached packing for the recipe in cache_dir (a LAMMPS data file, written with 17 digits so
// it reads back bit for bit), prepared and cached on first use. Velocities are zero.
packing load_or_prepare(const packing_recipe& r, const std::string& cache_dir);

// The recipe for `total` grains: prepared directly up to max_prepared, else the smallest
// replication c^3 that divides total into at most max_prepared (10,648 = 1331 x 2^3).
packing_recipe recipe_for(int total, int max_prepared = 2000);

// A periodic packing repeated c times along each axis (positions, types; velocities zero).
packing replicate(const packing& p, int c);

// Writes s (with its velocities) and box as a LAMMPS data file.
void write_data(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                const std::string& comment);

}  // namespace edwards::bench
