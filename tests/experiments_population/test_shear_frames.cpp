// The shear's frames as the population reads them: `edwards shear --frame-strain` writes a frame
// every so much strain, and the inherent structures (and the sheared start's x0) take frames
// spread evenly over those past the shear's transient, never frame 0.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "auxiliary_support.hpp"
#include "detail.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/shear.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

// 0.3 strain of the 32-grain packing with a frame every 0.05 (7 frames from strain 0, and the
// last one at the run's end).
shear_parameters frame_run(const std::string& output) {
  shear_parameters p;
  p.shear_rate = 1e-3;
  p.strain = 0.3;
  p.frame_strain = 0.05;
  p.output = output;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  return p;
}

}  // namespace

TEST_CASE("shear --frame-strain: a frame every so much strain, and bad values named") {
  edwards::testing::scratch_dir dir;
  const auto p = frame_run(dir.file("frames.h5"));
  const auto sum = run_shear(edwards::testing::auxiliary_packing(), p, io::run_metadata{});
  const double step_strain = p.shear_rate * sum.dt;
  const int n = io::snapshot_frames(p.output);
  REQUIRE(n >= 7);
  CHECK(n <= 8);  // the frames, and the end of the run unless it fell on a frame
  const double s0 = io::read_snapshot(p.output, 0).box.strain();
  const double first = io::read_snapshot(p.output, 1).box.strain() - s0;
  CHECK(std::abs(first - 0.05) <= 0.5 * step_strain);  // the nearest whole number of steps to 0.05
  for (int k = 2; k < 6; ++k) {
    CAPTURE(k);
    // Evenly spaced: every interval the same whole number of steps.
    const double s = io::read_snapshot(p.output, k).box.strain() - s0;
    CHECK(std::abs(s - k * first) <= 1e-9 * k);
  }
  // The sixth interval ends at the run's own end (0.3 strain, rounded up to a step), or one before.
  CHECK(std::abs(io::read_snapshot(p.output, 6).box.strain() - s0 - 0.3) <= 6.0 * step_strain);

  auto both = p;
  both.frame_every = 100;
  CHECK_THROWS_WITH_AS(both.validate(), doctest::Contains("frame_every = 100 and frame_strain = 0.05"),
                       std::invalid_argument);
  auto negative = p;
  negative.frame_strain = -1.0;
  CHECK_THROWS_WITH_AS(negative.validate(), doctest::Contains("frame_strain"), std::invalid_argument);
  auto still = p;
  still.shear_rate = 0.0;
  still.steps = 10;
  CHECK_THROWS_WITH_AS(still.validate(), doctest::Contains("shear_rate = 0"), std::invalid_argument);
}

TEST_CASE("The shear's frames for the inherent structures: the transient left out, the rest spread evenly") {
  edwards::testing::scratch_dir dir;
  const auto sp = frame_run(dir.file("frames.h5"));
  run_shear(edwards::testing::auxiliary_packing(), sp, io::run_metadata{});
  const int n = io::snapshot_frames(sp.output);
  population_parameters p;
  p.shear_trajectory = sp.output;

  // No transient: every frame but frame 0, and at most `count` of them, spread over the run.
  const auto all = population_detail::shear_frame_picks(p, 100);
  REQUIRE(static_cast<int>(all.size()) == n - 1);
  CHECK(all.front() == 1);
  CHECK(all.back() == n - 1);
  const auto three = population_detail::shear_frame_picks(p, 3);
  REQUIRE(three.size() == 3);
  CHECK(three[0] == 1);
  CHECK(three[1] == 1 + (n - 1) / 3);
  CHECK(three[2] == 1 + (2 * (n - 1)) / 3);

  // A transient of 0.12 strain: frames 1 and 2 (0.05, 0.10) left out, frame 3 (0.15) the first.
  p.shear_after_strain = 0.12;
  const auto late = population_detail::shear_frame_picks(p, 100);
  REQUIRE(static_cast<int>(late.size()) == n - 3);
  CHECK(late.front() == 3);

  // Fewer than two frames past the transient: the inherent structures are refused by name.
  p.shear_after_strain = 10.0;
  CHECK(population_detail::shear_frame_picks(p, 100).empty());
  CHECK_THROWS_WITH_AS(population_detail::measure_shear_inherent(p), doctest::Contains("shear_after_strain = 10"),
                       std::invalid_argument);
  p.shear_after_strain = -0.5;
  CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("shear_after_strain"), std::invalid_argument);
}
