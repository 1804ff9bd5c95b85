#pragma once
#include <string>
#include <vector>

namespace edwards::cli {

// The MPI ranks of the program (docs/performance.md, "Ensembles over MPI ranks"). A process that
// an MPI launcher (mpirun, mpiexec, srun) started joins the launcher's world when the program was
// built with MPI (modules/mpi), and edwards::ranks() is that world; a process started by hand
// does not touch MPI. Call once, after the command line is parsed and before the subcommand runs.
// `threads`: the --threads option (0: not given); with several ranks on one node and no count
// given, each rank takes its share of the cores (results do not depend on it).
void start_ranks(const std::string& subcommand, unsigned threads);

// True when an MPI launcher started this process (its environment says so).
[[nodiscard]] bool launched_by_mpi();

// This process's environment without the launcher's variables: a child process (a sweep point,
// a reproduce stage) is a program of its own, not a second copy of this rank.
[[nodiscard]] std::vector<std::string> child_environment();

// "edwards" on one rank, "edwards (rank r of P)" on several: the prefix of error messages.
[[nodiscard]] std::string who();

}  // namespace edwards::cli
