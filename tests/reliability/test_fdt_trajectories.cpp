// fdt with several independent trajectories (run on all threads): the numbers and every dataset
// of the output are the same with 1 and 2 threads; a run stopped at round boundaries and
// continued from its checkpoint ends bit-identical to the uninterrupted run; the trajectories
// differ from each other (their kicks and signs are their own).
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/core/parallel.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "reliability_support.hpp"

using namespace edwards;

namespace {

// 3 trajectories of the 64-grain packing, 2 forces, twins: ~3 x 1000 steps.
fdt_parameters setup(const io::loaded_packing& start, double friction) {
  fdt_parameters p;
  p.contact.friction = friction;
  p.shear_rate = 1e-3;
  const double dt = choose_time_step(0.0, start.state, start.box, p.contact);
  const double per_step = p.shear_rate * dt;
  p.transient_strain = 150.5 * per_step;  // 151 steps
  p.window_strain = 159.5 * per_step;     // 160 steps: interval 20, 8 lags
  p.lags = 8;
  p.origins = 2;
  p.forces = {2e-3, 4e-3};
  p.twin = true;
  p.seed = 4;
  p.trajectories = 3;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  p.health.every = 50;
  return p;
}

void check_same_numbers(const fdt_summary& a, const fdt_summary& b) {
  CHECK(a.steps_total == b.steps_total);
  CHECK(test::same_bits(a.energy_mean, b.energy_mean));
  REQUIRE(a.per_force.size() == b.per_force.size());
  for (std::size_t j = 0; j < a.per_force.size(); ++j) {
    REQUIRE(a.per_force[j].trajectories.size() == b.per_force[j].trajectories.size());
    for (std::size_t c = 0; c < a.per_force[j].fdt.components.size(); ++c) {
      const auto& x = a.per_force[j].fdt.components[c];
      const auto& y = b.per_force[j].fdt.components[c];
      CHECK(test::same_bits(x.temperature.value, y.temperature.value));
      CHECK(test::same_bits(x.temperature.error, y.temperature.error));
      CHECK(test::same_bits(x.automatic_temperature.value, y.automatic_temperature.value));
      CHECK(test::same_bits(x.error_by_group, y.error_by_group));
      for (std::size_t t = 0; t < a.per_force[j].trajectories.size(); ++t)
        CHECK(test::same_bits(a.per_force[j].trajectories[t].components[c].temperature.value,
                              b.per_force[j].trajectories[t].components[c].temperature.value));
    }
  }
}

void check_same_files(const std::string& a, const std::string& b) {
  const auto diff = test::differing_datasets(a, b);
  for (const auto& d : diff) MESSAGE("differs: " << d);
  CHECK(diff.empty());
  CHECK(test::datasets(a).size() > 10);
}

}  // namespace

TEST_CASE("fdt trajectories: 1 and 2 threads give identical numbers and files") {
  for (const auto& [mu, axes] : {std::pair{0.0, std::vector<int>{0}}, std::pair{0.3, std::vector<int>{0}},
                                 std::pair{0.0, std::vector<int>{0, 2}}}) {
    CAPTURE(mu);
    CAPTURE(axes.size());
    test::scratch_dir dir;
    const auto start = test::small_start();
    auto p = setup(start, mu);
    p.axes = axes;
    p.output = dir.file("one.h5");
    set_thread_count(1);
    const auto one = run_fdt(start, p, {});
    p.output = dir.file("two.h5");
    set_thread_count(2);
    const auto two = run_fdt(start, p, {});
    CHECK_FALSE(one.interrupted);
    CHECK(one.trajectories == 3);
    check_same_numbers(one, two);
    check_same_files(dir.file("one.h5"), dir.file("two.h5"));
    // The trajectories are not copies of each other, and the pooled analysis groups them.
    REQUIRE(one.per_force.front().trajectories.size() == 3);
    const auto& tr = one.per_force.front().trajectories;
    CHECK(tr[0].components[0].temperature.value != tr[1].components[0].temperature.value);
    CHECK(tr[1].components[0].temperature.value != tr[2].components[0].temperature.value);
    CHECK(one.per_force.front().fdt.realisations == 6);
    CHECK(one.per_force.front().fdt.groups == 3);
    CHECK(std::isfinite(one.per_force.front().fdt.components[0].error_by_group));
    // Two axes: the species (the axes' mean), then each species per axis.
    std::vector<std::string> names;
    for (const auto& c : one.per_force.front().fdt.components) names.push_back(c.name);
    if (axes.size() == 2) {
      const std::vector<std::string> expected{"large", "small", "large_x", "small_x", "large_z", "small_z"};
      CHECK(names == expected);
      const auto extra = analyse_axes(one.per_force.front(), one.species);
      CHECK(extra.isotropy.size() == 2);
      CHECK(extra.species_ratio.size() == 2);
    } else {
      CHECK(names == one.species);
      const auto extra = analyse_axes(one.per_force.front(), one.species);
      CHECK(extra.isotropy.empty());
      CHECK(extra.species_ratio.empty());
    }
  }
}

namespace {

// A run with these axes, stopped at round boundaries (inside the transients, then inside
// branches and windows) and continued on 1 or 2 threads, against the uninterrupted run.
void check_restarted(const std::vector<int>& axes) {
  test::scratch_dir dir;
  const auto start = test::small_start();
  auto p = setup(start, 0.3);
  p.axes = axes;
  p.output = dir.file("a.h5");
  set_thread_count(2);
  const auto whole = run_fdt(start, p, {});
  p.output = dir.file("b.h5");
  p.control.stop_after_steps = 400;
  auto part = run_fdt(start, p, {});
  CHECK(part.interrupted);
  int restarts = 0;
  while (part.interrupted && restarts < 50) {
    p.control.stop_after_steps = 517;
    set_thread_count(restarts % 2 == 0 ? 1 : 2);  // the thread count may change across a restart
    part = resume_fdt(dir.file("b.ckpt.h5"), p, {});
    ++restarts;
  }
  CHECK(restarts >= 5);
  check_same_numbers(whole, part);
  check_same_files(dir.file("a.h5"), dir.file("b.h5"));
}

}  // namespace

TEST_CASE("fdt trajectories: stopped at round boundaries and restarted, ends bit-identical") {
  SUBCASE("along x") { check_restarted({0}); }
  SUBCASE("along x and z at once (a branch's two-axis force in the checkpoint)") { check_restarted({0, 2}); }
}
