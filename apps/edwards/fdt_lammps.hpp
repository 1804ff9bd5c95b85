#pragma once
// `edwards fdt --backend lammps`: the Einstein-relation experiment with LAMMPS doing the dynamics
// (modules/lammps), through run_fdt's engine interface (fdt.hpp: fdt_engine).
#include <string>

#include "edwards/io/run_metadata.hpp"
#include "edwards/protocols/fdt.hpp"

namespace edwards::cli {

// What the command line asked for that the backend cannot honour (checked by fdt_with_lammps).
struct fdt_lammps_request {
  std::string restart;               // --restart
  bool checkpoint_options = false;   // --checkpoint, --checkpoint-every or --checkpoint-seconds given
};

// Runs `p` on `input` as run_fdt does (same observables, file, summary.json) with LAMMPS as the
// dynamics; under `mpirun -np K` LAMMPS decomposes the box over the K ranks, every rank runs
// every trajectory and rank 0 alone writes. Frictionless only (a branch is a new LAMMPS instance:
// tangential springs would restart from zero), damping none or viscoelastic; no checkpoints, no
// --restart, no --stop-after (refused, naming the option). Throws std::invalid_argument for
// those, and when the program was built without the backend.
fdt_summary fdt_with_lammps(const std::string& input, const fdt_parameters& p, const fdt_lammps_request& r,
                            io::run_metadata meta);

}  // namespace edwards::cli
