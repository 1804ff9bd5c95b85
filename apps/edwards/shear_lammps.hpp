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
// alone writes the output and prints. Checkpoints (--checkpoint-every, --stop-after, and
// --checkpoint-seconds on one rank) hold the backend's fork data (lammps_fork_data, springs
// included) with the observables and the plan; at each the run itself continues in
// from_fork_data of that data, so `restart` (a checkpoint path; every rank reads it) continues
// bit for bit on the same rank count. No signal handling (the ranks would have to agree on when
// one arrived). Returns the exit code (75 when stopped by --stop-after).
int shear_with_lammps(const std::string& input, const shear_parameters& p, const std::string& restart,
                      io::run_metadata meta);

}  // namespace edwards::cli
