// Numerical health: NaN or Inf, runaway kinetic energy and overlaps beyond a bound stop a run
// with a message saying what, at which step and which grain; the broken state is never
// checkpointed, so the last checkpoint stays the last good one.
#include <doctest/doctest.h>

#include <filesystem>
#include <limits>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/shear.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "reliability_support.hpp"

using namespace edwards;

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

template <class MD>
std::string failure_of(MD& md, const health_monitor& h, int steps) {
  try {
    for (int k = 0; k < steps; ++k) {
      md.step();
      h.after_step(md.state(), md.box(), md.totals(), md.step_count());
    }
  } catch (const numerical_failure& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("a NaN velocity injected into a running state stops the run at that step, naming the grain") {
  const auto start = test::small_start();
  contact_parameters c;
  const double dt = choose_time_step(0.0, start.state, start.box, c);
  with_contact_law(c, [&](auto law) {
    auto md = make_sheared_dynamics(start.state, lees_edwards_box(start.box.length(), 1e-3), law, dt);
    health_limits limits;
    limits.every = 1000;  // the full check is not due: the per-step totals check must catch it
    const health_monitor h(limits, md.totals().energy, "test");
    for (int k = 0; k < 20; ++k) md.step();
    // A grain in contact (a rattler's NaN would wait for the full check).
    Eigen::Index g = 0;
    while (contacts_of(md).contact_numbers()[static_cast<std::size_t>(g)] == 0) ++g;
    md.state().v(0, g) = not_a_number;
    const auto what = failure_of(md, h, 50);
    CAPTURE(what);
    CHECK(what.find("step 21") != std::string::npos);  // the very next step
    CHECK(what.find("not finite") != std::string::npos);
    CHECK(what.find("grain id") != std::string::npos);
    CHECK(what.find("no checkpoint was written yet") != std::string::npos);
    return 0;
  });
}

TEST_CASE("an infinite force, a runaway kinetic energy and a deep overlap are each named") {
  const auto start = test::small_start();
  contact_parameters c;
  const double dt = choose_time_step(0.0, start.state, start.box, c);
  with_contact_law(c, [&](auto law) {
    auto md = make_sheared_dynamics(start.state, lees_edwards_box(start.box.length()), law, dt);
    const double e0 = md.totals().energy;
    health_monitor h({}, e0, "test");
    h.set_last_checkpoint("run.ckpt.h5", 0);
    CHECK_NOTHROW(h.full_check(md.state(), md.box(), md.totals(), 0));

    auto s = md.state();
    s.f(2, 5) = std::numeric_limits<double>::infinity();
    const std::string who = "grain id " + std::to_string(s.id[5]) + " (index 5";
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 7), doctest::Contains(who.c_str()), numerical_failure);
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 7), doctest::Contains("has force"), numerical_failure);
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 7),
                         doctest::Contains("the last good checkpoint is run.ckpt.h5 (step 0)"), numerical_failure);

    // One grain carrying 2000 times the packing's elastic energy as kinetic energy.
    s = md.state();
    s.v(0, 9) = std::sqrt(2.0 * 2000.0 * e0 / s.mass[9]);
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 8), doctest::Contains("runaway kinetic energy"),
                         numerical_failure);
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 8), doctest::Contains("(index 9"), numerical_failure);

    // Grain 3 moved onto its neighbour: overlap beyond 0.5 of the smaller radius.
    s = md.state();
    Eigen::Index j = 0;
    double best = 1e300;
    for (Eigen::Index k = 0; k < s.n(); ++k)
      if (k != 3) {
        const double d = md.box().minimum_image(vec3(s.x.col(k) - s.x.col(3))).norm();
        if (d < best) {
          best = d;
          j = k;
        }
      }
    const vec3 d = md.box().minimum_image(vec3(s.x.col(j) - s.x.col(3)));
    s.x.col(3) += d * (1.0 - 0.5 * (s.radius[3] + s.radius[j]) / d.norm());  // centres at half contact
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 9), doctest::Contains("overlap"), numerical_failure);
    CHECK_THROWS_WITH_AS(h.full_check(s, md.box(), md.totals(), 9), doctest::Contains("step 9"), numerical_failure);
    return 0;
  });
}

TEST_CASE("shear: a failure mid-run keeps the last good checkpoint and a readable output") {
  test::scratch_dir dir;
  const auto start = test::small_start();
  shear_parameters p;
  p.shear_rate = 1e-3;
  p.steps = 2000;
  p.output = dir.file("s.h5");
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  p.control.checkpoint_steps = 200;
  p.health.every = 50;
  // The run starts from the streaming profile (no peculiar kinetic energy) and heats up; a
  // bound of 1e-9 of the elastic energy trips within the first few hundred steps.
  p.health.kinetic_factor = 1e-9;
  std::string what;
  try {
    run_shear(start, p, {});
  } catch (const numerical_failure& e) {
    what = e.what();
  }
  CAPTURE(what);
  REQUIRE_FALSE(what.empty());
  CHECK(what.find("runaway kinetic energy") != std::string::npos);
  CHECK(what.find("the last good checkpoint is " + dir.file("s.ckpt.h5")) != std::string::npos);
  const auto c = io::read_checkpoint(dir.file("s.ckpt.h5"));
  CHECK(what.find(fmt::format("(step {})", c.step)) != std::string::npos);
  CHECK(c.step % 200 == 0);
  CHECK(io::snapshot_frames(dir.file("s.h5")) >= 1);
  CHECK_FALSE(io::read_series(dir.file("s.h5")).empty());
}

TEST_CASE("shear: a NaN velocity in the starting state is refused by name before anything is written") {
  test::scratch_dir dir;
  auto start = test::small_start();
  start.state.v(1, 4) = not_a_number;
  shear_parameters p;
  p.steps = 100;
  p.keep_velocities = true;
  p.output = dir.file("n.h5");
  p.control.progress_seconds = 0.0;
  CHECK_THROWS_WITH_AS(run_shear(start, p, {}), doctest::Contains("velocity[4][1]: value nan is not finite"),
                       io::io_error);
  CHECK_FALSE(std::filesystem::exists(dir.file("n.ckpt.h5")));
  CHECK_FALSE(std::filesystem::exists(dir.file("n.h5")));
}
