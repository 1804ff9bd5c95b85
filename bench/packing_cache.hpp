#pragma once
#include <string>

#include "edwards/protocols/packing.hpp"

namespace edwards::bench {

// How a benchmark packing is made: the paper's mixture at 10 MPa (prepare_packing's pressure
// servo), or, quicker for large N, compression to a volume fraction.
struct packing_recipe {
  int grains = 200;
  double pressure = 3.45e-4;  // 10 MPa for glass
  double fraction = 0.0;      // > 0: target_fraction mode instead of the pressure servo
  std::uint64_t seed = 1;
};

// The cached packing for the recipe in cache_dir (a LAMMPS data file, written with 17 digits so
// it reads back bit for bit), prepared and cached on first use. Velocities are zero.
packing load_or_prepare(const packing_recipe& r, const std::string& cache_dir);

// Writes s (with its velocities) and box as a LAMMPS data file.
void write_data(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                const std::string& comment);

}  // namespace edwards::bench
