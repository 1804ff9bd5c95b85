// Nothing left corrupt: `edwards shear` and `edwards fdt` run as child processes are killed
// with SIGKILL at random moments (fixed-seed delays), each time restarted from whatever
// checkpoint is left. After every kill the checkpoint and the output file that exist must be
// readable (read_checkpoint, read_snapshot, read_series), and an output must exist whenever a
// checkpoint does. The chain of restarts must end with an output whose every dataset equals
// the uninterrupted run's. SIGINT and SIGTERM: the run checkpoints, closes its files, says so
// on stderr and exits 130 / 143; the restart from that checkpoint completes identically.
#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "reliability_support.hpp"

using namespace edwards;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

void check_readable(const std::string& out, const std::string& ckpt) {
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
int kill_chain(const std::vector<std::string>& args, const std::string& out, const std::string& ckpt, int kills,
               double whole, std::mt19937& rng, const test::scratch_dir& dir) {
  std::uniform_real_distribution<double> delay(0.05 * whole, 0.3 * whole);
  int killed = 0;
  for (int k = 0; k < kills; ++k) {
    auto a = with(args, {"-o", out});
    if (fs::exists(ckpt)) a = with(a, {"--restart", ckpt});
    test::child_process c(a, dir.file("kill" + std::to_string(k)));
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
      CHECK(code == 128 + SIGKILL);
      ++killed;
    } else {
      CAPTURE(c.stderr_text());
      CHECK(code == 0);
    }
    check_readable(out, ckpt);
    if (exited) break;
  }
  auto a = with(args, {"-o", out});
  if (fs::exists(ckpt)) a = with(a, {"--restart", ckpt});
  const auto r = test::run_edwards(a, dir.file("finish"));
  CAPTURE(r.err);
  CHECK(r.code == 0);
  return killed;
}

// Runs the uninterrupted reference `args -o ref.h5`; returns its wall time in seconds.
double timed_reference(const std::vector<std::string>& args, const test::scratch_dir& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(test::run_edwards(with(args, {"-o", dir.file("ref.h5")}), dir.file("ref")).code == 0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_same_files(const std::string& a, const std::string& b) {
  const auto diff = test::differing_datasets(a, b);
  for (const auto& d : diff) MESSAGE("differs: " << d);
  CHECK(diff.empty());
}

// SIGINT or SIGTERM once the run is under way (its first checkpoint written).
void interrupt_and_restart(const std::vector<std::string>& args, const std::string& out, const std::string& ckpt,
                           int sig, const std::string& ref, const test::scratch_dir& dir) {
  test::child_process c(with(args, {"-o", out}), dir.file("signal"));
  for (int k = 0; k < 6000 && !fs::exists(ckpt); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(fs::exists(ckpt));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  c.signal(sig);
  const int code = c.wait();
  const auto err = c.stderr_text();
  CAPTURE(err);
  CHECK(code == 128 + sig);
  CHECK(err.find(fmt::format("signal {} received", sig)) != std::string::npos);
  CHECK(err.find("checkpoint " + ckpt) != std::string::npos);
  CHECK(err.find("--restart") != std::string::npos);
  check_readable(out, ckpt);
  CHECK(std::get<std::int64_t>(io::read_attribute(out, "/results", "interrupted")) == 1);
  CHECK_FALSE(fs::exists(out + ".part"));  // closed and published
  const auto r = test::run_edwards(with(args, {"-o", out, "--restart", ckpt}), dir.file("resume"));
  CAPTURE(r.err);
  CHECK(r.code == 0);
  check_same_files(ref, out);
}

}  // namespace

TEST_CASE("shear and fdt survive SIGKILL at random moments, and SIGINT / SIGTERM, losing nothing") {
  test::scratch_dir dir;
  const auto pack = dir.file("pack.h5");
  test::write_small_packing(pack);
  std::mt19937 rng(20261214);
  int killed = 0;

  SUBCASE("shear") {
    const std::vector<std::string> args = {"shear", "-i", pack, "--rate", "1e-4", "--steps", "20000", "--mu", "0.3",
                                           "--frame-every", "2000", "--checkpoint-every", "500",
                                           "--progress-seconds", "0"};
    const double whole = timed_reference(args, dir);
    killed += kill_chain(args, dir.file("k.h5"), dir.file("k.ckpt.h5"), 5, whole, rng, dir);
    check_same_files(dir.file("ref.h5"), dir.file("k.h5"));
    interrupt_and_restart(args, dir.file("i.h5"), dir.file("i.ckpt.h5"), SIGINT, dir.file("ref.h5"), dir);
    MESSAGE("shear: " << killed << " SIGKILLs");
    CHECK(killed >= 3);
  }
  SUBCASE("fdt") {
    const auto start = test::small_start();
    contact_parameters c;
    const double per_step = 1e-3 * choose_time_step(0.0, start.state, start.box, c);
    const std::vector<std::string> args = {
        "fdt", "-i", pack, "--rate", "1e-3", "--transient-strain", fmt::format("{}", 999.5 * per_step),
        "--window-strain", fmt::format("{}", 799.5 * per_step), "--lags", "8", "--origins", "3", "-f", "2e-3", "4e-3",
        "--twin", "--no-figures", "--checkpoint-every", "300", "--progress-seconds", "0"};
    const double whole = timed_reference(args, dir);
    killed += kill_chain(args, dir.file("k.h5"), dir.file("k.ckpt.h5"), 5, whole, rng, dir);
    check_same_files(dir.file("ref.h5"), dir.file("k.h5"));
    interrupt_and_restart(args, dir.file("t.h5"), dir.file("t.ckpt.h5"), SIGTERM, dir.file("ref.h5"), dir);
    MESSAGE("fdt: " << killed << " SIGKILLs");
    CHECK(killed >= 3);
  }
}
