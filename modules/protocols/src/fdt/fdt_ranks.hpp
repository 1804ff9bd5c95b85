#pragma once
// Internals of run_fdt (not installed): the trajectories of one run spread over the ranks of
// edwards::ranks() (core/ranks.hpp; `mpirun -np P edwards fdt`). Every rank holds all K
// trajectory objects but advances only its own (trajectory k on rank k mod P); each keeps its
// random streams keyed by (seed, k), so its numbers are those of a one-process run. Before a
// checkpoint and before the analysis, the others' trajectories are gathered into rank 0's copies
// (through the same archive the checkpoint holds, so a copy is exact, as a restart is), and rank
// 0 then writes the file, the checkpoint and the summary as a one-process run would.
//
// The loop's decisions are collective, so every rank takes the same rounds as a one-process run:
// step counts and unfinished trajectories are summed over the ranks, a stop requested on any
// rank (a signal) stops all, and a checkpoint by wall time is rank 0's clock's call.
//
// Replicated (an fdt_engine, which decomposes each trajectory over the ranks itself): every rank
// advances every trajectory, so counts are not summed and nothing is gathered; the decisions
// (a stop, a checkpoint by wall time) are still collective.
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/core/ranks.hpp"
#include "edwards/observables/archive.hpp"
#include "fdt_trajectory.hpp"

namespace edwards::fdt_detail {

// An archive as bytes and back, exactly (doubles as their bits), for the trip between ranks.
[[nodiscard]] std::string archive_bytes(const archive& a);
[[nodiscard]] archive archive_from_bytes(const std::string& bytes);

class fdt_team {
 public:
  explicit fdt_team(std::size_t trajectories, bool replicated = false)
      : g_(&ranks()),
        mine_(items_of_rank(trajectories, replicated ? 0 : g_->rank(), replicated ? 1 : g_->size())),
        replicated_(replicated) {}

  [[nodiscard]] bool root() const { return g_->root(); }
  [[nodiscard]] std::size_t size() const { return g_->size(); }
  [[nodiscard]] const std::vector<std::size_t>& mine() const { return mine_; }

  // Over all ranks: the steps taken, and the trajectories not finished.
  template <class Trajectories>
  [[nodiscard]] std::uint64_t steps_done(const Trajectories& traj) const {
    std::vector<std::uint64_t> v{0};
    for (const auto k : mine_) v[0] += traj[k].position().done;
    if (!replicated_) g_->sum(v);
    return v[0];
  }
  template <class Trajectories>
  [[nodiscard]] std::size_t active(const Trajectories& traj) const {
    std::vector<std::uint64_t> v{0};
    for (const auto k : mine_) v[0] += traj[k].finished() ? 0 : 1;
    if (!replicated_) g_->sum(v);
    return static_cast<std::size_t>(v[0]);
  }
  // True on every rank when true on any.
  [[nodiscard]] bool any(bool flag) const {
    std::vector<std::uint64_t> v{flag ? 1u : 0u};
    g_->sum(v);
    return v[0] > 0;
  }
  // Rank 0's flag, on every rank.
  [[nodiscard]] bool root_says(bool flag) const {
    std::vector<std::uint64_t> v{flag ? 1u : 0u};
    g_->broadcast(v);
    return v[0] > 0;
  }

  // Rank 0's copies of every other rank's trajectories brought to where those are.
  template <class Trajectories>
  void gather(Trajectories& traj) const {
    if (g_->size() == 1 || replicated_) return;
    std::string bytes;
    if (!root()) {
      archive a;
      io::checkpoint unused;  // only trajectory 0 saves into the checkpoint itself, and it is rank 0's
      for (const auto k : mine_) traj[k].save(unused, a);
      bytes = archive_bytes(a);
    }
    const auto parts = g_->gather(bytes);
    for (std::size_t r = 1; r < parts.size(); ++r) {
      const archive remote = archive_from_bytes(parts[r]);
      for (const auto k : items_of_rank(traj.size(), r, g_->size())) traj[k].restore(remote);
    }
  }

 private:
  const rank_group* g_;
  std::vector<std::size_t> mine_;
  bool replicated_ = false;
};

}  // namespace edwards::fdt_detail
