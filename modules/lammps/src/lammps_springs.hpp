#pragma once
// Private to the LAMMPS backend: the tangential springs (Mindlin displacements) that LAMMPS'
// pair granular keeps in its contact-history fix, NEIGH_HISTORY_GRANULAR (a FixNeighHistory),
// read from one LAMMPS instance and given to another, so that a fork continues its parent with
// the parent's springs. docs/lammps.md, "The forks carry the tangential springs", says why this
// goes through the fix's own per-atom exchange records and not through write_restart /
// read_restart. This header names no LAMMPS type; lammps_springs.cpp is the only file that
// includes LAMMPS' C++ headers.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace edwards::lammps_detail {

// Every atom's contact history, as FixNeighHistory packs it when an atom moves to another MPI
// rank (pack_exchange): {n, then per partner: its LAMMPS id, then `values` doubles}. Indexed by
// LAMMPS id - 1 (the state's order). `values` is 0 when the pair style keeps no history.
struct spring_records {
  int values = 0;
  std::vector<std::vector<double>> by_atom;
};

// The records of all atoms of `lmp` (a LAMMPS handle), gathered from every rank. They are
// current after a `run` (LAMMPS copies the neighbour list's histories into them at the end of
// every run) or, in a fork that has not run since, the ones it was given. Collective.
[[nodiscard]] spring_records gather_springs(void* lmp, std::size_t atoms);

// Gives each atom of `lmp` owned by this rank its record from `r` (as FixNeighHistory receives
// a migrating atom's, unpack_exchange) and then loads them into the histories of the current
// neighbour list (FixNeighHistory::post_neighbor, with every listed pair accepted, not only the
// pairs that overlapped when the list was built). Call it after the instance's setup run and
// before its first step: no force evaluation may come between (a setup would clear the springs
// of pairs that do not overlap in its geometry and rescale those at the Coulomb limit with its
// full-step velocities). Collective.
void scatter_springs(void* lmp, const spring_records& r);

}  // namespace edwards::lammps_detail
