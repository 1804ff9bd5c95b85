#pragma once
// The order in which run_all (subprocess.hpp) starts its children, apart from the processes, so
// that a test can drive it with children that are not processes (tests/unit/test_child_schedule).
#include <algorithm>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <vector>

namespace edwards::cli {

// The exit code of a child that is not started because a child it waits for failed.
inline constexpr int not_run = 125;

// after[k]: the children (indices below k) that must have ended with exit 0 before child k may
// start. At most `parallel` run at once. Each free slot goes to the first waiting child in index
// order whose inputs have ended; a child whose input failed is not run (code not_run), and so,
// in turn, its own dependents. Whichever running child ends first frees its slot for the next at
// once. start(k) starts child k; poll(k) is its exit code once it has ended and nothing while it
// runs; idle() is called after a round of polls that found none ended. Returns the exit codes
// in index order.
template <class Start, class Poll, class Idle>
std::vector<int> schedule_children(const std::vector<std::vector<std::size_t>>& after, int parallel, Start start,
                                   Poll poll, Idle idle) {
  const std::size_t n = after.size();
  for (std::size_t k = 0; k < n; ++k)
    for (const auto d : after[k])
      if (d >= k) throw std::logic_error("run_all: a child can wait only for children before it");
  const auto slots = static_cast<std::size_t>(std::max(1, parallel));
  enum class phase : char { waiting, running, ended };
  std::vector<phase> at(n, phase::waiting);
  std::vector<int> codes(n, 0);
  std::vector<std::size_t> running;
  std::size_t ended = 0;
  while (ended < n) {
    // Decide every waiting child in index order while slots are free. A child only waits for
    // earlier ones, so one that is not run is decided before its dependents in the same scan.
    for (std::size_t k = 0; k < n && running.size() < slots; ++k) {
      if (at[k] != phase::waiting) continue;
      const auto& inputs = after[k];
      const bool failed = std::any_of(inputs.begin(), inputs.end(),
                                      [&](std::size_t d) { return at[d] == phase::ended && codes[d] != 0; });
      const bool ready =
          std::all_of(inputs.begin(), inputs.end(), [&](std::size_t d) { return at[d] == phase::ended; });
      if (failed) {
        codes[k] = not_run;
        at[k] = phase::ended;
        ++ended;
      } else if (ready) {
        start(k);
        at[k] = phase::running;
        running.push_back(k);
      }
    }
    if (running.empty()) continue;  // only children not run were decided this round
    for (bool one_ended = false; !one_ended;) {
      for (auto it = running.begin(); it != running.end(); ++it)
        if (const std::optional<int> code = poll(*it)) {
          codes[*it] = *code;
          at[*it] = phase::ended;
          ++ended;
          running.erase(it);
          one_ended = true;
          break;
        }
      if (!one_ended) idle();
    }
  }
  return codes;
}

}  // namespace edwards::cli
