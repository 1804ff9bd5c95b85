#pragma once
// The kill and signal checks of the reliability tests (test_kill, test_kill_anneal): `edwards`
// as a child process killed with SIGKILL at random moments and restarted from whatever
// checkpoint is left, or stopped with SIGINT / SIGTERM and restarted.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include <fmt/core.h>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "reliability_support.hpp"

namespace edwards::test {

namespace fs = std::filesystem;

inline std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

inline void check_readable(const std::string& out, const std::string& ckpt) {
  if (fs::exists(ckpt)) {
    CHECK_NOTHROW(io::read_checkpoint(ckpt));
    CHECK(fs::exists(out));  // published before the checkpoint that follows it
  }
  if (fs::exists(out)) {
    CHECK_NOTHROW(io::read_snapshot(out));
    CHECK_NOTHROW(io::read_series(out));
  }
}

// Runs `args -o out`, killing it `kills` times at random delays and restarting from the
// checkpoint left; then runs it to the end. Returns the number of processes actually killed.
// The delays are fractions (5 % to 30 %) of the uninterrupted run's wall time `whole`, so the
// kills land inside the run however fast or loaded the machine is.
inline int kill_chain(const std::vector<std::string>& args, const std::string& out, const std::string& ckpt,
                      int kills, double whole, std::mt19937& rng, const scratch_dir& dir) {
  std::uniform_real_distribution<double> delay(0.05 * whole, 0.3 * whole);
  int killed = 0;
  for (int k = 0; k < kills; ++k) {
    auto a = with(args, {"-o", out});
    if (fs::exists(ckpt)) a = with(a, {"--restart", ckpt});
    child_process c(a, dir.file("kill" + std::to_string(k)));
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(delay(rng));
    int code = -1;
    bool exited = false;
    while (!exited && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      exited = c.poll(code);
    }
    if (!exited) {
      c.signal(SIGKILL);
      code = c.wait();
      // The run may have finished between the last poll and the signal (a race of at most one
      // poll interval, seen once in CI): that is a completed run, not a kill.
      exited = code == 0;
      if (!exited) {
        CHECK(code == 128 + SIGKILL);
        ++killed;
      }
    }
    if (exited) {
      CAPTURE(c.stderr_text());
      CHECK(code == 0);
    }
    check_readable(out, ckpt);
    if (exited) break;
  }
  auto a = with(args, {"-o", out});
  if (fs::exists(ckpt)) a = with(a, {"--restart", ckpt});
  const auto r = run_edwards(a, dir.file("finish"));
  CAPTURE(r.err);
  CHECK(r.code == 0);
  return killed;
}

// Runs the uninterrupted reference `args -o ref.h5`; returns its wall time in seconds.
inline double timed_reference(const std::vector<std::string>& args, const scratch_dir& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run_edwards(with(args, {"-o", dir.file("ref.h5")}), dir.file("ref")).code == 0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline void check_same_files(const std::string& a, const std::string& b) {
  const auto diff = differing_datasets(a, b);
  for (const auto& d : diff) MESSAGE("differs: " << d);
  CHECK(diff.empty());
}

// SIGINT or SIGTERM once the run is under way: `delay` seconds after its first checkpoint. A run
// that finished before the signal landed (exit 0: the delay came from a reference timed on a
// busier machine) tested nothing, so it is run again with half the delay, up to 4 times.
inline void interrupt_and_restart(const std::vector<std::string>& args, const std::string& out,
                                  const std::string& ckpt, int sig, const std::string& ref, const scratch_dir& dir,
                                  double delay = 0.2) {
  int code = 0;
  std::string err;
  for (int attempt = 0; attempt < 4; ++attempt, delay *= 0.5) {
    fs::remove(out);
    fs::remove(ckpt);
    child_process c(with(args, {"-o", out}), dir.file("signal"));
    for (int k = 0; k < 6000 && !fs::exists(ckpt); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    REQUIRE(fs::exists(ckpt));
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    c.signal(sig);
    code = c.wait();
    err = c.stderr_text();
    if (code != 0) break;
    MESSAGE("the run finished before signal " << sig << " after " << delay << " s; again with half the delay");
  }
  CAPTURE(err);
  CHECK(code == 128 + sig);
  CHECK(err.find(fmt::format("signal {} received", sig)) != std::string::npos);
  CHECK(err.find("checkpoint " + ckpt) != std::string::npos);
  CHECK(err.find("--restart") != std::string::npos);
  check_readable(out, ckpt);
  CHECK(std::get<std::int64_t>(io::read_attribute(out, "/results", "interrupted")) == 1);
  CHECK_FALSE(fs::exists(out + ".part"));  // closed and published
  const auto r = run_edwards(with(args, {"-o", out, "--restart", ckpt}), dir.file("resume"));
  CAPTURE(r.err);
  CHECK(r.code == 0);
  check_same_files(ref, out);
}

}  // namespace edwards::test
