#include "edwards/mpi/mpi_ranks.hpp"

#include <mpi.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace edwards::mpi {

namespace {

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(rc, text, &length);
  throw std::runtime_error(std::string("MPI: ") + what +
                           " failed: " + std::string(text, static_cast<std::size_t>(length)));
}

// MPI's counts are ints: a message of 2 GiB or more is refused by name rather than truncated.
int count_of(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(std::string("MPI: ") + what + " of " + std::to_string(n) +
                             " bytes; accepted: below 2 GiB per rank (fewer trajectories per run)");
  return static_cast<int>(n);
}

void finalize_at_exit() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (initialized && !finalized) MPI_Finalize();
}

class world final : public rank_group {
 public:
  world() {
    int r = 0, s = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    MPI_Comm_size(MPI_COMM_WORLD, &s);
    rank_ = static_cast<std::size_t>(r);
    size_ = static_cast<std::size_t>(s);
    char version[MPI_MAX_LIBRARY_VERSION_STRING];
    int length = 0;
    MPI_Get_library_version(version, &length);
    std::string v(version, static_cast<std::size_t>(length));
    // The first line names the library and its version; the rest is build detail.
    name_ = "MPI (" + v.substr(0, v.find_first_of("\n,")) + ")";
  }
  [[nodiscard]] std::size_t rank() const override { return rank_; }
  [[nodiscard]] std::size_t size() const override { return size_; }
  void sum(std::vector<std::uint64_t>& v) const override {
    check(MPI_Allreduce(MPI_IN_PLACE, v.data(), count_of(v.size(), "sum"), MPI_UINT64_T, MPI_SUM,
                        MPI_COMM_WORLD),
          "MPI_Allreduce");
  }
  void broadcast(std::vector<std::uint64_t>& v) const override {
    check(MPI_Bcast(v.data(), count_of(v.size(), "broadcast"), MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  }
  [[nodiscard]] std::vector<std::string> gather(const std::string& bytes) const override {
    const int mine = count_of(bytes.size(), "gather");
    std::vector<int> counts(root() ? size_ : 0), displacements(root() ? size_ : 0);
    check(MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    std::string all;
    if (root()) {
      std::size_t total = 0;
      for (std::size_t r = 0; r < size_; ++r) {
        displacements[r] = count_of(total, "gather (all ranks)");
        total += static_cast<std::size_t>(counts[r]);
      }
      all.resize(total);
      count_of(total, "gather (all ranks)");
    }
    check(MPI_Gatherv(bytes.data(), mine, MPI_BYTE, all.data(), counts.data(), displacements.data(), MPI_BYTE,
                      0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::string> out;
    for (std::size_t r = 0; root() && r < size_; ++r)
      out.push_back(
          all.substr(static_cast<std::size_t>(displacements[r]), static_cast<std::size_t>(counts[r])));
    return out;
  }
  void broadcast(std::string& bytes) const override {
    std::vector<std::uint64_t> n{bytes.size()};
    broadcast(n);
    bytes.resize(n[0]);
    check(MPI_Bcast(bytes.data(), count_of(bytes.size(), "broadcast"), MPI_BYTE, 0, MPI_COMM_WORLD),
          "MPI_Bcast");
  }
  void barrier() const override { check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }
  [[noreturn]] void abort(int code) const override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);  // MPI_Abort does not return; this is for the compiler
  }
  [[nodiscard]] std::string implementation() const override { return name_; }

 private:
  std::size_t rank_ = 0, size_ = 1;
  std::string name_;
};

}  // namespace

std::shared_ptr<const rank_group> start() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    std::atexit(finalize_at_exit);
  }
  static const auto g = std::make_shared<const world>();
  return g;
}

std::size_t ranks_on_this_node() {
  MPI_Comm node;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node),
        "MPI_Comm_split_type");
  int n = 1;
  MPI_Comm_size(node, &n);
  MPI_Comm_free(&node);
  return static_cast<std::size_t>(n);
}

}  // namespace edwards::mpi
