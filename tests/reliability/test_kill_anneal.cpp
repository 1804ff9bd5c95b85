// Nothing left corrupt, for `edwards anneal` (kill_support.hpp, as test_kill does for shear and
// fdt): the run is killed with SIGKILL at random moments (fixed-seed delays, 5 % to 30 % of the
// uninterrupted run's wall time, so they land in every phase), each time restarted from
// whatever checkpoint is left; after every kill the checkpoint and the output that exist are
// readable, and the chain ends with an output whose every dataset equals the uninterrupted
// run's. SIGINT and SIGTERM: exit 130 / 143, the message, readable closed files, and the
// restart completes identically. A stop by --stop-after exits 75.
#include <doctest/doctest.h>

#include "anneal_support.hpp"
#include "kill_support.hpp"

using namespace edwards;
using namespace edwards::test;

TEST_CASE("anneal survives SIGKILL at random moments, and SIGINT / SIGTERM, losing nothing") {
  scratch_dir dir;
  const auto input = dir.file("input.h5");
  write_anneal_input(input);
  // Paths 1-3, route 2 and the replica: 190 000 steps, about 2 s.
  auto args = anneal_arguments(input, {10000, 10000, 20000, 10000});
  args = with(args, {"--checkpoint-every", "2000"});
  const double whole = timed_reference(args, dir);
  MESSAGE("anneal: uninterrupted run " << whole << " s");
  const auto ref = dir.file("ref.h5");
  CHECK(std::get<std::int64_t>(io::read_attribute(ref, "/results", "interrupted")) == 0);
  CHECK(io::snapshot_frames(ref) == 3 + 5);

  std::mt19937 rng(20261215);
  const int killed = kill_chain(args, dir.file("k.h5"), dir.file("k.ckpt.h5"), 6, whole, rng, dir);
  check_same_files(ref, dir.file("k.h5"));
  MESSAGE("anneal: " << killed << " SIGKILLs");
  CHECK(killed >= 3);  // as test_kill: the delays are random, a chain may finish early

  // Signals well inside the run (a quarter and half of the wall time), and --stop-after.
  interrupt_and_restart(args, dir.file("i.h5"), dir.file("i.ckpt.h5"), SIGINT, ref, dir, 0.25 * whole);
  interrupt_and_restart(args, dir.file("t.h5"), dir.file("t.ckpt.h5"), SIGTERM, ref, dir, 0.5 * whole);
  const auto stopped = run_edwards(with(args, {"-o", dir.file("s.h5"), "--stop-after", "55555"}), dir.file("stop"));
  CAPTURE(stopped.err);
  CHECK(stopped.code == 75);
  CHECK(stopped.err.find("stop requested at step 55555") != std::string::npos);
  const auto rest = run_edwards(with(args, {"-o", dir.file("s.h5"), "--restart", dir.file("s.ckpt.h5")}), dir.file("rest"));
  CAPTURE(rest.err);
  CHECK(rest.code == 0);
  check_same_files(ref, dir.file("s.h5"));
}
