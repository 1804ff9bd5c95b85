#pragma once
#include <string>

namespace edwards::bench {

// One LAMMPS run of a deck on one core (OMP_NUM_THREADS=1, no mpirun), in its own directory.
struct lammps_run {
  std::string lmp = "lmp";      // the binary
  std::string deck;             // input script (path)
  std::string data;             // data file passed as -var data
  double mu = 0.3;              // -var mu
  long steps = 0;               // -var nsteps
  std::string work_dir;         // where the log goes
};

struct lammps_timing {
  double loop_seconds = 0.0;  // LAMMPS' own "Loop time", setup excluded
  double cpu_fraction = 1.0;  // its "% CPU use" over the loop: below 1 when the machine is busy
  long steps = 0;
  long atoms = 0;
};

// Runs it and parses "Loop time of T on 1 procs for K steps with N atoms" from the log.
// Throws std::runtime_error (with the log's tail) when lmp fails or the line is missing.
lammps_timing run_lammps(const lammps_run& r);

// Parses the loop-time line out of a LAMMPS log text (exposed for reuse by the oracle tests).
lammps_timing parse_loop_time(const std::string& log_text);

// True when `lmp` can be executed.
bool lammps_available(const std::string& lmp = "lmp");

}  // namespace edwards::bench
