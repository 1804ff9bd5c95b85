#include "subprocess.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "edwards/core/parallel.hpp"
#include "ranks_setup.hpp"

namespace edwards::cli {

void start(child& c) {
  std::vector<std::string> argv_s{"edwards"};
  argv_s.insert(argv_s.end(), c.args.begin(), c.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!c.log.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, c.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  // Without the MPI launcher's variables: a child of a rank is a program of its own.
  auto env_s = child_environment();
  std::vector<char*> env;
  for (auto& e : env_s) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error(std::string("cannot start a child process: ") + std::strerror(rc));
  c.pid = pid;
}

namespace {

int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

// The exit code of a child that has ended (reaped), or nothing while it runs.
std::optional<int> poll(child& c) {
  int status = 0;
  pid_t r = 0;
  while ((r = waitpid(c.pid, &status, WNOHANG)) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (r == 0) return std::nullopt;
  c.pid = -1;
  return exit_code(status);
}

}  // namespace

int wait(child& c) {
  int status = 0;
  while (waitpid(c.pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  c.pid = -1;
  return exit_code(status);
}

std::vector<int> run_all(std::vector<child>& children, int parallel) {
  std::vector<int> codes(children.size(), 0);
  // Children running side by side share this process's threads: each gets its part (at least
  // one), unless its arguments name a count. Results do not depend on it (docs/reliability.md);
  // without it every child would take all cores and the machine would be oversubscribed.
  const auto side_by_side = static_cast<unsigned>(std::clamp<std::size_t>(children.size(), 1, std::max(1, parallel)));
  const unsigned share = std::max(1u, thread_count() / side_by_side);
  for (auto& c : children)
    if (std::find(c.args.begin(), c.args.end(), "--threads") == c.args.end())
      c.args.insert(c.args.begin(), {"--threads", std::to_string(share)});
  const std::size_t n = children.size();
  for (std::size_t k = 0; k < n; ++k)
    for (const auto d : children[k].after)
      if (d >= k) throw std::logic_error("run_all: a child can wait only for children before it");
  enum class phase : char { waiting, running, ended };
  std::vector<phase> at(n, phase::waiting);
  std::vector<std::size_t> running;
  std::size_t ended = 0;
  while (ended < n) {
    // Start, in index order, every waiting child whose inputs are ready while slots are free; a
    // child whose input failed ends at once, not run (its own dependents come later in the scan).
    for (std::size_t k = 0; k < n && static_cast<int>(running.size()) < parallel; ++k) {
      if (at[k] != phase::waiting) continue;
      const auto& after = children[k].after;
      const bool failed = std::any_of(after.begin(), after.end(), [&](std::size_t d) {
        return at[d] == phase::ended && codes[d] != 0;
      });
      const bool ready = std::all_of(after.begin(), after.end(), [&](std::size_t d) { return at[d] == phase::ended; });
      if (failed) {
        codes[k] = not_run;
        at[k] = phase::ended;
        ++ended;
      } else if (ready) {
        start(children[k]);
        at[k] = phase::running;
        running.push_back(k);
      }
    }
    if (running.empty()) continue;  // only children not run were decided this round
    // Whichever child ends first frees its slot for the next at once (waiting for the oldest left
    // a core idle while a short child's slot waited on a long one). Polled every 20 ms: children
    // last seconds to minutes. Only this loop's own children are reaped (no waitpid(-1)).
    for (bool one_ended = false; !one_ended;) {
      for (auto it = running.begin(); it != running.end(); ++it)
        if (const auto code = poll(children[*it])) {
          codes[*it] = *code;
          at[*it] = phase::ended;
          ++ended;
          running.erase(it);
          one_ended = true;
          break;
        }
      if (!one_ended) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return codes;
}

}  // namespace edwards::cli
