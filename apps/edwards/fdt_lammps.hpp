#pragma once
// `edwards fdt --backend lammps`: the Einstein-relation experiment with LAMMPS doing the dynamics
// (modules/lammps), through run_fdt's engine interface (fdt.hpp: fdt_engine).
#include <string>

#include "edwards/io/run_metadata.hpp"
#include "edwards/protocols/fdt.hpp"

namespace edwards::cli {

// What the command line asked for beyond fdt_parameters.
struct fdt_lammps_request {
  std::string restart;  // --restart: a checkpoint of an earlier fdt --backend lammps run
};

// Runs `p` on `input` as run_fdt does (same observables, file, summary.json) with LAMMPS as the
// dynamics; under `mpirun -np K` LAMMPS decomposes the box over the K ranks, every rank runs
// every trajectory and rank 0 alone writes. Frictional or frictionless (the forks carry the
// tangential springs), damping none or viscoelastic. Checkpoints (--checkpoint, its cadences,
// --stop-after, a signal) are written at origin-window boundaries only, where the run continues
// in a fork of itself, and --restart continues such a checkpoint bit for bit (on the same rank
// count): run_fdt / resume_fdt with an engine (fdt.hpp). Throws std::invalid_argument for what
// it refuses (naming the field), and when the program was built without the backend.
fdt_summary fdt_with_lammps(const std::string& input, const fdt_parameters& p, const fdt_lammps_request& r,
                            io::run_metadata meta);

}  // namespace edwards::cli
