// The rank partition (core/ranks.hpp): every work item on exactly one rank, item 0 on rank 0,
// the assignment fixed by (item, ranks) alone; the single-process group is the identity.
#include <doctest/doctest.h>

#include <set>
#include <stdexcept>

#include "edwards/core/ranks.hpp"

using namespace edwards;

TEST_CASE("items_of_rank: every item on exactly one rank, cyclic, item 0 on rank 0") {
  for (std::size_t ranks = 1; ranks <= 5; ++ranks)
    for (std::size_t n = 0; n <= 11; ++n) {
      std::multiset<std::size_t> seen;
      for (std::size_t r = 0; r < ranks; ++r)
        for (const auto k : items_of_rank(n, r, ranks)) {
          CHECK(rank_of_item(k, ranks) == r);
          seen.insert(k);
        }
      CHECK(seen.size() == n);
      for (std::size_t k = 0; k < n; ++k) CHECK(seen.count(k) == 1);
    }
  CHECK(items_of_rank(3, 0, 2) == std::vector<std::size_t>{0, 2});
  CHECK(items_of_rank(3, 1, 2) == std::vector<std::size_t>{1});
  CHECK(items_of_rank(2, 3, 4).empty());  // more ranks than items: the last ones idle
  CHECK_THROWS_AS((void)items_of_rank(3, 2, 2), std::invalid_argument);
  CHECK_THROWS_AS((void)items_of_rank(3, 0, 0), std::invalid_argument);
}

TEST_CASE("the default group is one process, and its collectives are the identity") {
  const auto& g = ranks();
  CHECK(g.rank() == 0);
  CHECK(g.size() == 1);
  CHECK(g.root());
  CHECK(g.implementation() == "none");
  std::vector<std::uint64_t> v{3, 5};
  g.sum(v);
  g.broadcast(v);
  CHECK(v == std::vector<std::uint64_t>{3, 5});
  CHECK(g.gather("abc") == std::vector<std::string>{"abc"});
  CHECK_THROWS_AS(set_rank_group(nullptr), std::invalid_argument);
}
