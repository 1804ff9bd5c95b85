#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace edwards {

// The processes of one run (`mpirun -np P edwards ...`), as the experiments see them: a rank, a
// size and the few collective operations an ensemble of independent work items needs. The
// libraries know only this interface, so they build and run without MPI; the `edwards` program
// installs an MPI implementation (modules/mpi) when it was built with MPI and started by a
// launcher, and the single process otherwise.
//
// Work items (fdt's trajectories, sweep's points) go to ranks by a fixed rule that does not
// depend on timing (rank_of_item: cyclic, item k on rank k mod P), and each item keeps its own
// counter-based random stream keyed by (seed, k). An item's numbers are therefore those of a
// one-process run, whatever P; rank 0 alone writes files, after gathering the items in order.
//
// Every operation is collective: all ranks call it, in the same order.
class rank_group {
 public:
  virtual ~rank_group() = default;
  [[nodiscard]] virtual std::size_t rank() const = 0;
  [[nodiscard]] virtual std::size_t size() const = 0;
  // Element-wise sum over the ranks, in place on every rank (counts and flags: exact).
  virtual void sum(std::vector<std::uint64_t>& v) const = 0;
  // Rank 0's values, in place on every rank (v has the same length everywhere).
  virtual void broadcast(std::vector<std::uint64_t>& v) const = 0;
  // Every rank's bytes, on rank 0 in rank order (rank 0's own first); empty on the others.
  [[nodiscard]] virtual std::vector<std::string> gather(const std::string& bytes) const = 0;
  // Rank 0's bytes on every rank.
  virtual void broadcast(std::string& bytes) const = 0;
  // Waits until every rank has arrived.
  virtual void barrier() const = 0;
  // Ends every rank of the run with `code` (an error on one rank that the others, waiting in a
  // collective, would never hear of). The single process just exits.
  [[noreturn]] virtual void abort(int code) const = 0;
  // "MPI (Open MPI 4.1.4)" or "none": for the metadata.
  [[nodiscard]] virtual std::string implementation() const = 0;

  [[nodiscard]] bool root() const { return rank() == 0; }
};

// The fixed assignment of item k of n to a rank: cyclic, so that item 0 (the one a run of a
// single item would do) is on rank 0 and items of different cost interleave.
[[nodiscard]] constexpr std::size_t rank_of_item(std::size_t item, std::size_t ranks) {
  return ranks == 0 ? 0 : item % ranks;
}
// The items of `rank` among n, in increasing order.
[[nodiscard]] std::vector<std::size_t> items_of_rank(std::size_t n, std::size_t rank, std::size_t ranks);

// The group of this process: a single rank unless set_rank_group installed another (the program
// does so once, before any experiment starts).
[[nodiscard]] const rank_group& ranks();
void set_rank_group(std::shared_ptr<const rank_group> g);
// A group of one process (what ranks() is by default; tests use it as a reference).
[[nodiscard]] std::shared_ptr<const rank_group> single_rank_group();

}  // namespace edwards
