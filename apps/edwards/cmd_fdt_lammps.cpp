// `edwards fdt --backend lammps` (fdt_lammps.hpp): the checks of what the backend cannot honour,
// then run_fdt (or resume_fdt, --restart) with the LAMMPS engine (fdt_lammps_engine.hpp).
// Registers no subcommand of its own: cmd_fdt.cpp calls it.
#include "fdt_lammps.hpp"

#include <stdexcept>

#include "edwards/io/snapshot.hpp"
#ifdef EDWARDS_HAVE_LAMMPS
#include "fdt_lammps_engine.hpp"
#endif

namespace edwards::cli {

#ifndef EDWARDS_HAVE_LAMMPS

fdt_summary fdt_with_lammps(const std::string&, const fdt_parameters&, const fdt_lammps_request&, io::run_metadata) {
  throw std::invalid_argument(
      "--backend = lammps, but this edwards was built without the LAMMPS backend (accepted: native; install "
      "liblammps-dev and libopenmpi-dev, scripts/setup.sh, and rebuild)");
}

#else

fdt_summary fdt_with_lammps(const std::string& input, const fdt_parameters& p, const fdt_lammps_request& r,
                            io::run_metadata meta) {
  p.validate();
  lammps_options o;
  o.contact = p.contact;
  o.dt = 1.0;  // a placeholder for the check: the run's dt is chosen from the packing
  o.validate();
  // Checkpoints, --stop-after and --restart: run_fdt / resume_fdt with the engine, which writes
  // them at origin-window boundaries (fdt.hpp; docs/lammps.md, "Checkpoints and restarts").
  if (!r.restart.empty()) return resume_fdt(r.restart, p, std::move(meta), lammps_engine_factory());
  return run_fdt(io::read_packing(input), p, std::move(meta), lammps_engine_factory());
}

#endif

}  // namespace edwards::cli
