#include <doctest/doctest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "edwards/analysis/trigger.hpp"

using namespace edwards;

namespace {
std::vector<std::uint64_t> fired(const trigger& t, std::uint64_t upto) {
  std::vector<std::uint64_t> s;
  for (std::uint64_t k = 0; k <= upto; ++k)
    if (t(k)) s.push_back(k);
  return s;
}
}  // namespace

TEST_CASE("basic triggers fire at the documented steps") {
  CHECK(fired(periodic(3), 10) == std::vector<std::uint64_t>{0, 3, 6, 9});
  CHECK(fired(periodic(4, 2), 12) == std::vector<std::uint64_t>{2, 6, 10});
  CHECK(fired(after(7), 10) == std::vector<std::uint64_t>{8, 9, 10});
  CHECK(fired(before(3), 10) == std::vector<std::uint64_t>{0, 1, 2});
  CHECK(fired(on(5), 10) == std::vector<std::uint64_t>{5});
  CHECK(fired(always(), 3) == std::vector<std::uint64_t>{0, 1, 2, 3});
  CHECK(fired(never(), 3).empty());
  CHECK(fired(trigger{}, 3).empty());
  CHECK_THROWS_AS((void)periodic(0), std::invalid_argument);
  CHECK(periodic(1u << 20)(std::uint64_t{1} << 40));  // no overflow at large steps
}

TEST_CASE("and / or / not combinators") {
  CHECK(fired(periodic(2) && after(5), 12) == std::vector<std::uint64_t>{6, 8, 10, 12});
  CHECK(fired(on(1) || periodic(5), 12) == std::vector<std::uint64_t>{0, 1, 5, 10});
  CHECK(fired(!periodic(2) && before(6), 12) == std::vector<std::uint64_t>{1, 3, 5});
  CHECK((periodic(2) && after(5)).describe() == "(periodic(2, 0) and after(5))");
}
