// Nothing left corrupt: `edwards shear` and `edwards fdt` run as child processes are killed
// with SIGKILL at random moments (fixed-seed delays), each time restarted from whatever
// checkpoint is left. After every kill the checkpoint and the output file that exist must be
// readable (read_checkpoint, read_snapshot, read_series), and an output must exist whenever a
// checkpoint does. The chain of restarts must end with an output whose every dataset equals
// the uninterrupted run's. SIGINT and SIGTERM: the run checkpoints, closes its files, says so
// on stderr and exits 130 / 143; the restart from that checkpoint completes identically.
#include <doctest/doctest.h>

#include "edwards/protocols/sheared_system.hpp"
#include "kill_support.hpp"

using namespace edwards;
using namespace edwards::test;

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
