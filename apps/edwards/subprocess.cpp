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
  // Children running side by side share this process's threads: each gets its part (at least
  // one), unless its arguments name a count. Results do not depend on it (docs/reliability.md);
  // without it every child would take all cores and the machine would be oversubscribed.
  const auto side_by_side = static_cast<unsigned>(std::clamp<std::size_t>(children.size(), 1, std::max(1, parallel)));
  const unsigned share = std::max(1u, thread_count() / side_by_side);
  for (auto& c : children)
    if (std::find(c.args.begin(), c.args.end(), "--threads") == c.args.end())
      c.args.insert(c.args.begin(), {"--threads", std::to_string(share)});
  std::vector<std::vector<std::size_t>> after;
  for (const auto& c : children) after.push_back(c.after);
  // Polled every 20 ms (children last seconds to minutes); only this call's own children are
  // reaped (no waitpid(-1)).
  return schedule_children(
      after, parallel, [&](std::size_t k) { start(children[k]); }, [&](std::size_t k) { return poll(children[k]); },
      [] { std::this_thread::sleep_for(std::chrono::milliseconds(20)); });
}

}  // namespace edwards::cli
