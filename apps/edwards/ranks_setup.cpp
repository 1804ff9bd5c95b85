#include "ranks_setup.hpp"

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "edwards/core/parallel.hpp"
#include "edwards/core/ranks.hpp"
#ifdef EDWARDS_HAVE_MPI
#include "edwards/mpi/mpi_ranks.hpp"
#endif

extern char** environ;

namespace edwards::cli {

namespace {

// The variables by which Open MPI, PMIx launchers (srun --mpi=pmix, prterun) and MPICH / Intel
// MPI's hydra tell a process its rank. A child must not inherit them (child_environment).
constexpr std::array<std::string_view, 5> launcher_prefixes{"OMPI_", "PMIX_", "PMI_", "HYDRA_", "MPI_LOCAL"};
constexpr std::array<const char*, 4> launcher_rank_variables{"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK",
                                                             "PMI_SIZE"};

// The size the launcher announced, when it says (1 otherwise).
long announced_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) return std::max(1L, std::strtol(v, nullptr, 10));
  return 1;
}

// Subcommands that know what to do on several ranks: fdt and sweep spread their work items;
// shear's LAMMPS backend decomposes the box (a native shear on every rank would only repeat
// itself, as before; shear_lammps.cpp); info prints and writes nothing.
bool runs_on_ranks(const std::string& subcommand, bool with_mpi) {
  if (subcommand == "shear" || subcommand == "info") return true;
  return with_mpi && (subcommand == "fdt" || subcommand == "sweep");
}

}  // namespace

bool launched_by_mpi() {
  return std::any_of(launcher_rank_variables.begin(), launcher_rank_variables.end(),
                     [](const char* v) { return std::getenv(v) != nullptr; });
}

void start_ranks(const std::string& subcommand, unsigned threads) {
  if (!launched_by_mpi()) return;
#ifdef EDWARDS_HAVE_MPI
  constexpr bool with_mpi = true;
#else
  constexpr bool with_mpi = false;
#endif
  const long size = announced_size();
  if (size > 1 && !runs_on_ranks(subcommand, with_mpi))
    throw std::invalid_argument(fmt::format(
        "{} under an MPI launcher with {} ranks: every rank would run the whole {} and write the same files; "
        "accepted: mpirun -np P for {}shear --backend lammps, one process for {}{}",
        subcommand, size, subcommand, with_mpi ? "fdt, sweep and " : "", subcommand,
        with_mpi
            ? ""
            : " (this program was built without MPI: install libopenmpi-dev, configure with -DEDWARDS_MPI=ON "
              "and rebuild for fdt and sweep)"));
  if (subcommand == "shear" || subcommand == "info") return;  // LAMMPS starts MPI itself
#ifdef EDWARDS_HAVE_MPI
  set_rank_group(mpi::start());
  const auto& g = ranks();
  // Rank 0 reports; the others say only what is theirs to say (warnings, errors).
  if (!g.root()) spdlog::set_level(spdlog::level::warn);
  const bool counted = threads > 0 || std::getenv("EDWARDS_THREADS") != nullptr;
  if (!counted && g.size() > 1) {
    const auto local = static_cast<unsigned>(std::max<std::size_t>(1, mpi::ranks_on_this_node()));
    set_thread_count(std::max(1u, std::thread::hardware_concurrency() / local));
  }
#else
  (void)threads;
#endif
}

std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string_view v(*e);
    if (std::none_of(launcher_prefixes.begin(), launcher_prefixes.end(),
                     [&](std::string_view p) { return v.starts_with(p); }))
      env.emplace_back(v);
  }
  return env;
}

std::string who() {
  const auto& g = ranks();
  return g.size() > 1 ? fmt::format("edwards (rank {} of {})", g.rank(), g.size()) : std::string("edwards");
}

}  // namespace edwards::cli
