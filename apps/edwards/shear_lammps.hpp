#pragma once
// `edwards shear --backend lammps`: the shear run through the LAMMPS backend (modules/lammps).
#include <string>

#include "edwards/io/run_metadata.hpp"
#include "edwards/protocols/shear.hpp"

namespace edwards::cli {

// Whether this program was built with the LAMMPS backend (liblammps-dev found at build time).
bool lammps_backend_built();

// Shears `input` as run_shear does (same observables, output file and summary), with LAMMPS
// doing the dynamics; under `mpirun -np K` LAMMPS decomposes the box over the K ranks and rank 0
// alone writes the output and prints. No checkpoints and no --restart (LAMMPS' contact histories
// are not saved), no signal handling (the ranks would have to agree on when one arrived).
// Returns the exit code.
int shear_with_lammps(const std::string& input, const shear_parameters& p, const std::string& restart,
                      io::run_metadata meta);

}  // namespace edwards::cli
