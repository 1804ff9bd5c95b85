// Determinism: the same inputs and seed give bit-identical output datasets across processes,
// for pack, shear and fdt; the checkpoint cadence (and so wall-clock timing) changes nothing.
// (The engine is single-threaded per run; parallelism is across processes: docs/reliability.md.)
#include <doctest/doctest.h>

#include "edwards/protocols/sheared_system.hpp"
#include "reliability_support.hpp"

using namespace edwards;

namespace {

void check_identical(const std::string& a, const std::string& b) {
  const auto diff = test::differing_datasets(a, b);
  for (const auto& d : diff) MESSAGE("differs: " << d);
  CHECK(diff.empty());
  CHECK(test::datasets(a).size() > 8);
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

}  // namespace

TEST_CASE("pack, shear and fdt are bit-for-bit reproducible across runs") {
  test::scratch_dir dir;
  const std::vector<std::string> pack = {"pack", "--grains", "48", "--seed", "3"};
  REQUIRE(test::run_edwards(with(pack, {"-o", dir.file("p1.h5")}), dir.file("p1")).code == 0);
  REQUIRE(test::run_edwards(with(pack, {"-o", dir.file("p2.h5")}), dir.file("p2")).code == 0);
  check_identical(dir.file("p1.h5"), dir.file("p2.h5"));

  const std::vector<std::string> shear = {"shear", "-i", dir.file("p1.h5"), "--rate", "1e-3", "--steps", "3000",
                                          "--mu", "0.3", "--frame-every", "1000", "--progress-seconds", "0"};
  REQUIRE(test::run_edwards(with(shear, {"-o", dir.file("s1.h5")}), dir.file("s1")).code == 0);
  REQUIRE(test::run_edwards(with(shear, {"-o", dir.file("s2.h5"), "--checkpoint-every", "77"}), dir.file("s2")).code == 0);
  check_identical(dir.file("s1.h5"), dir.file("s2.h5"));

  const std::vector<std::string> fdt = {"fdt", "-i", dir.file("p1.h5"), "--rate", "1e-3", "--transient-strain", "0.02",
                                        "--window-strain", "0.05", "--lags", "8", "--origins", "3", "-f", "2e-3",
                                        "--no-figures", "--progress-seconds", "0", "--seed", "9"};
  REQUIRE(test::run_edwards(with(fdt, {"-o", dir.file("f1.h5")}), dir.file("f1")).code == 0);
  REQUIRE(test::run_edwards(with(fdt, {"-o", dir.file("f2.h5"), "--checkpoint-seconds", "0.01"}), dir.file("f2")).code ==
          0);
  check_identical(dir.file("f1.h5"), dir.file("f2.h5"));
}
