// The order in which `edwards reproduce` and `edwards sweep` start their child processes
// (apps/edwards/child_schedule.hpp, what run_all runs): driven here by children that are
// durations on a clock, so every start and end is known.
#include <doctest/doctest.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "child_schedule.hpp"

using edwards::cli::not_run;
using edwards::cli::schedule_children;

namespace {

// Child k runs for duration[k] ticks and ends with code[k]. idle() is one tick.
struct clock_children {
  clock_children(std::vector<int> d, std::vector<int> c, std::vector<std::vector<std::size_t>> a)
      : duration(std::move(d)), code(std::move(c)), after(std::move(a)) {}

  std::vector<int> duration, code;
  std::vector<std::vector<std::size_t>> after;
  int now = 0, running = 0, most_running = 0;
  std::vector<int> started_at, ended_at;
  std::vector<std::size_t> start_order;

  std::vector<int> run(int parallel) {
    const auto n = duration.size();
    started_at.assign(n, -1);
    ended_at.assign(n, -1);
    return schedule_children(
        after, parallel,
        [&](std::size_t k) {
          started_at[k] = now;
          start_order.push_back(k);
          most_running = std::max(most_running, ++running);
        },
        [&](std::size_t k) -> std::optional<int> {
          if (now < started_at[k] + duration[k]) return std::nullopt;
          if (ended_at[k] < 0) {
            ended_at[k] = now;
            --running;
          }
          return code[k];
        },
        [&] { ++now; });
  }
};

}  // namespace

TEST_CASE("a child starts only after its inputs ended, and a free slot goes to the first ready child") {
  // 0: long; 1: short; 2 waits for 0; 3 needs nothing. Two slots.
  clock_children c{{10, 2, 3, 4}, {0, 0, 0, 0}, {{}, {}, {0}, {}}};
  const auto codes = c.run(2);
  CHECK(codes == std::vector<int>{0, 0, 0, 0});
  // 1's slot goes to 3 (2 is not ready), without waiting for 0, the oldest.
  CHECK(c.start_order == std::vector<std::size_t>{0, 1, 3, 2});
  CHECK(c.started_at[3] == c.ended_at[1]);
  CHECK(c.started_at[2] >= c.ended_at[0]);
  CHECK(c.most_running == 2);
}

TEST_CASE("never more than `parallel` at once, and every child runs") {
  clock_children c{{3, 1, 4, 1, 5, 9, 2, 6}, {0, 0, 0, 0, 0, 0, 0, 0}, std::vector<std::vector<std::size_t>>(8)};
  const auto codes = c.run(3);
  CHECK(codes == std::vector<int>(8, 0));
  CHECK(c.most_running == 3);
  CHECK(c.start_order.size() == 8);
  CHECK(std::none_of(c.started_at.begin(), c.started_at.end(), [](int t) { return t < 0; }));
}

TEST_CASE("a failed input: its dependents, and theirs, are not run; the others are") {
  // 0 fails; 1 waits for 0; 2 waits for 1; 3 is independent; 4 waits for 3.
  clock_children c{{2, 1, 1, 3, 1}, {7, 0, 0, 0, 0}, {{}, {0}, {1}, {}, {3}}};
  const auto codes = c.run(2);
  CHECK(codes == std::vector<int>{7, not_run, not_run, 0, 0});
  CHECK(c.started_at[1] < 0);
  CHECK(c.started_at[2] < 0);
  CHECK(c.started_at[4] >= c.ended_at[3]);
}

TEST_CASE("one slot runs the children one after the other in index order when they are independent") {
  clock_children c{{2, 2, 2}, {0, 3, 0}, std::vector<std::vector<std::size_t>>(3)};
  const auto codes = c.run(1);
  CHECK(codes == std::vector<int>{0, 3, 0});  // a failure without dependents stops nothing
  CHECK(c.start_order == std::vector<std::size_t>{0, 1, 2});
  CHECK(c.most_running == 1);
}

TEST_CASE("a child may wait only for children before it") {
  clock_children c{{1, 1}, {0, 0}, {{1}, {}}};
  CHECK_THROWS_AS(c.run(2), std::logic_error);
}
