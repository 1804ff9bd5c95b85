// The tangential springs of pair granular, carried from one LAMMPS instance to another through
// the contact-history fix's own per-atom records (lammps_springs.hpp; docs/lammps.md, "The
// forks carry the tangential springs"). The only file of the backend that uses LAMMPS' C++
// classes (Debian's liblammps-dev installs their headers); it calls public members of LAMMPS'
// Fix interface (size_restart, pack_exchange, unpack_exchange, post_neighbor), which pair
// granular's FixNeighHistory implements, and reads the instance's atom ids.

// MPI's C API only (LAMMPS' headers include mpi.h; OpenMPI would add its deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1

#include "lammps_springs.hpp"

// Debian's liblammps-dev installs LAMMPS' C++ headers but not the fmt they were written against
// (LAMMPS bundles fmt 7 as fmt::v7_lmp): pointers.h includes "fmt/format.h", which is then the
// system's fmt 9, and utils.h names fmt::make_args_checked, which fmt 9 no longer has. Nothing
// here calls LAMMPS' fmt-based logging; this declaration only lets utils.h parse (it is never
// instantiated).
#include <fmt/format.h>
#if FMT_VERSION >= 90000
namespace fmt {
template <typename... Args, typename S>
auto make_args_checked(const S&, const Args&... args) {
  return make_format_args(args...);
}
}  // namespace fmt
#endif

#include <atom.h>
#include <fix.h>
#include <force.h>
#include <lammps.h>
#include <modify.h>
#include <mpi.h>
#include <pair.h>

#include <stdexcept>
#include <string>

namespace edwards::lammps_detail {

namespace {

// The fix pair granular makes for its contact histories (PairGranular::init_style, at the first
// run's init; one per instance, always this ID in this LAMMPS version).
constexpr const char* history_fix_id = "NEIGH_HISTORY_GRANULAR";

LAMMPS_NS::Fix* history_fix(LAMMPS_NS::LAMMPS* lmp) {
  const int k = lmp->modify->find_fix(history_fix_id);
  return k < 0 ? nullptr : lmp->modify->fix[k];
}

}  // namespace

spring_records gather_springs(void* handle, std::size_t atoms) {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(handle);
  LAMMPS_NS::Fix* fix = history_fix(lmp);
  // This rank's atoms: {id, length, record} each; the record is FixNeighHistory::pack_exchange's.
  std::vector<double> mine;
  int values = 0;
  if (fix) {
    const int nlocal = lmp->atom->nlocal;
    const auto* tag = lmp->atom->tag;
    std::vector<double> record;
    for (int i = 0; i < nlocal; ++i) {
      record.resize(static_cast<std::size_t>(fix->size_restart(i)));  // its restart record is 1 longer
      const int m = fix->pack_exchange(i, record.data());
      mine.push_back(static_cast<double>(tag[i]));
      mine.push_back(static_cast<double>(m));
      mine.insert(mine.end(), record.begin(), record.begin() + m);
      const int partners = static_cast<int>(record[0]);
      if (partners > 0) values = (m - 1) / partners - 1;
    }
  }
  const MPI_Comm world = lmp->world;
  int ranks = 1;
  MPI_Comm_size(world, &ranks);
  spring_records r;
  MPI_Allreduce(&values, &r.values, 1, MPI_INT, MPI_MAX, world);
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks), 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  std::size_t total = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    offsets[k] = static_cast<int>(total);
    total += static_cast<std::size_t>(counts[k]);
  }
  std::vector<double> all(total);
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                 world);

  r.by_atom.assign(atoms, {});
  for (std::size_t pos = 0; pos + 2 <= all.size();) {
    const auto id = static_cast<long long>(all[pos]);
    const auto m = static_cast<std::size_t>(all[pos + 1]);
    if (id < 1 || static_cast<std::size_t>(id) > atoms || pos + 2 + m > all.size())
      throw std::runtime_error("lammps backend: a contact-history record of atom " + std::to_string(id) +
                               " does not fit (LAMMPS ids 1.." + std::to_string(atoms) + ")");
    const auto first = all.begin() + static_cast<std::ptrdiff_t>(pos + 2);
    r.by_atom[static_cast<std::size_t>(id - 1)].assign(first, first + static_cast<std::ptrdiff_t>(m));
    pos += 2 + m;
  }
  return r;
}

void scatter_springs(void* handle, const spring_records& r) {
  auto* lmp = static_cast<LAMMPS_NS::LAMMPS*>(handle);
  LAMMPS_NS::Fix* fix = history_fix(lmp);
  if (!fix)
    throw std::logic_error(std::string("lammps backend: no fix ") + history_fix_id +
                           " to give the springs to (pair granular makes it at its first run)");
  const int nlocal = lmp->atom->nlocal;
  const auto* tag = lmp->atom->tag;
  std::vector<double> record;
  for (int i = 0; i < nlocal; ++i) {
    const auto id = static_cast<std::size_t>(tag[i]);
    if (id < 1 || id > r.by_atom.size())
      throw std::runtime_error("lammps backend: atom " + std::to_string(id) +
                               " has no contact-history record");
    record = r.by_atom[id - 1];
    if (record.empty()) record.assign(1, 0.0);  // no partners
    fix->unpack_exchange(i, record.data());
  }
  // post_neighbor copies each atom's records into the histories of its pairs in the current
  // neighbour list, but only for the pairs the list marked as overlapping when it was built
  // (and the first post_neighbor, in the setup, has cleared those marks), or for every pair if
  // the pair style says its interactions reach beyond contact. Say so for this one call: every
  // pair the parent had in contact then gets its spring, whatever this instance's geometry was
  // at its setup; pairs without a record get none.
  LAMMPS_NS::Pair* pair = lmp->force->pair;
  const int beyond = pair->beyond_contact;
  pair->beyond_contact = 1;
  fix->post_neighbor();
  pair->beyond_contact = beyond;
}

}  // namespace edwards::lammps_detail
