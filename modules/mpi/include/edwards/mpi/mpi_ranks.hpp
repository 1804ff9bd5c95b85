#pragma once
#include <cstddef>
#include <memory>

#include "edwards/core/ranks.hpp"

namespace edwards::mpi {

// Initialises MPI (once; threads: funneled, only the calling thread talks to MPI) and returns
// MPI_COMM_WORLD as a rank_group. MPI is finalised at exit, unless something else (LAMMPS) has
// done it already. Call only in a process an MPI launcher started: a process started by hand
// would become a singleton rank, which costs a runtime start and gains nothing.
[[nodiscard]] std::shared_ptr<const rank_group> start();

// The ranks of the world that share this node (for the default thread count per rank).
[[nodiscard]] std::size_t ranks_on_this_node();

}  // namespace edwards::mpi
