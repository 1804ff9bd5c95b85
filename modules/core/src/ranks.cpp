#include "edwards/core/ranks.hpp"

#include <cstdlib>
#include <stdexcept>

namespace edwards {

namespace {

// One process: every collective is the identity.
class single_rank final : public rank_group {
 public:
  [[nodiscard]] std::size_t rank() const override { return 0; }
  [[nodiscard]] std::size_t size() const override { return 1; }
  void sum(std::vector<std::uint64_t>&) const override {}
  void broadcast(std::vector<std::uint64_t>&) const override {}
  [[nodiscard]] std::vector<std::string> gather(const std::string& bytes) const override { return {bytes}; }
  void broadcast(std::string&) const override {}
  void barrier() const override {}
  [[noreturn]] void abort(int code) const override { std::exit(code); }
  [[nodiscard]] std::string implementation() const override { return "none"; }
};

std::shared_ptr<const rank_group>& current() {
  static std::shared_ptr<const rank_group> g = single_rank_group();
  return g;
}

}  // namespace

std::vector<std::size_t> items_of_rank(std::size_t n, std::size_t rank, std::size_t ranks) {
  if (ranks == 0 || rank >= ranks)
    throw std::invalid_argument("items_of_rank: rank " + std::to_string(rank) + " of " +
                                std::to_string(ranks) + "; accepted: rank < ranks, ranks >= 1");
  std::vector<std::size_t> items;
  for (std::size_t k = rank; k < n; k += ranks) items.push_back(k);
  return items;
}

std::shared_ptr<const rank_group> single_rank_group() {
  static const auto g = std::make_shared<const single_rank>();
  return g;
}

const rank_group& ranks() { return *current(); }

void set_rank_group(std::shared_ptr<const rank_group> g) {
  if (!g) throw std::invalid_argument("set_rank_group: null group");
  current() = std::move(g);
}

}  // namespace edwards
