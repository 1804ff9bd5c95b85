// Exact restart: a run stopped (at several points) and continued from its checkpoint in fresh
// objects ends bit-identical to the uninterrupted run: every dataset of the output file
// (frames, every recorded series, the fdt analysis), the final positions, velocities, forces,
// neighbour list and contact histories. Frictionless and frictional, shear and fdt (with
// stops inside the transient, inside perturbed branches and inside the unperturbed window).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/run_control.hpp"
#include "edwards/protocols/shear.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "reliability_support.hpp"

using namespace edwards;

namespace {

using test::same_bits;


void check_same_checkpoint(const io::checkpoint& a, const io::checkpoint& b) {
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK(a.state.x == b.state.x);
  CHECK(a.state.v == b.state.v);
  CHECK(a.state.w == b.state.w);
  CHECK(a.state.f == b.state.f);
  CHECK(a.state.torque == b.state.torque);
  CHECK(a.state.image == b.state.image);
  CHECK(a.box.strain() == b.box.strain());
  CHECK(a.neighbors.neighbors == b.neighbors.neighbors);
  CHECK(a.neighbors.positions_at_build == b.neighbors.positions_at_build);
  CHECK(a.neighbors.builds == b.neighbors.builds);
  CHECK(a.contact_history.rows() == b.contact_history.rows());
  CHECK((a.contact_history.cols() == b.contact_history.cols() && a.contact_history == b.contact_history));
  // Observable accumulators and the experiment's position.
  CHECK(a.blobs.size() == b.blobs.size());
  for (const auto& [k, m] : a.blobs) {
    CAPTURE(k);
    REQUIRE(b.blobs.contains(k));
    CHECK(same_bits(b.blobs.at(k), m));
  }
}

void check_same_files(const std::string& a, const std::string& b) {
  const auto diff = test::differing_datasets(a, b);
  for (const auto& d : diff) MESSAGE("differs: " << d);
  CHECK(diff.empty());
  CHECK(test::datasets(a).size() > 10);
}

shear_parameters shear_setup(double friction) {
  shear_parameters p;
  p.contact.friction = friction;
  p.shear_rate = 1e-3;  // fast (strain 0.45 in 3000 steps), so the list is rebuilt and grains move
  p.steps = 3000;
  p.sample_every = 10;
  p.frame_every = 500;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  p.health.every = 100;
  return p;
}

}  // namespace

TEST_CASE("shear: stopped twice and restarted, the run ends bit-identical to the uninterrupted one") {
  for (const double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    test::scratch_dir dir;
    const auto start = test::small_start();
    io::run_metadata meta;
    auto p = shear_setup(mu);
    p.output = dir.file("a.h5");
    const auto whole = run_shear(start, p, meta);
    CHECK_FALSE(whole.interrupted);

    p.output = dir.file("b.h5");
    p.control.checkpoint_steps = 250;  // extra checkpoints on the way change nothing
    p.control.stop_after_steps = 1013;
    CHECK(run_shear(start, p, meta).interrupted);
    p.control.stop_after_steps = 1100;
    CHECK(resume_shear(dir.file("b.ckpt.h5"), p, meta).interrupted);
    CHECK(io::read_checkpoint(dir.file("b.ckpt.h5")).step == 2113);
    p.control.stop_after_steps = 0;
    const auto resumed = resume_shear(dir.file("b.ckpt.h5"), p, meta);
    CHECK_FALSE(resumed.interrupted);

    check_same_files(dir.file("a.h5"), dir.file("b.h5"));
    const auto ca = io::read_checkpoint(dir.file("a.ckpt.h5"));
    const auto cb = io::read_checkpoint(dir.file("b.ckpt.h5"));
    check_same_checkpoint(ca, cb);
    CHECK(ca.step == 3000);
    CHECK(ca.neighbors.builds > 2);  // the list was rebuilt (after the restarts too)
    if (mu > 0) CHECK(ca.contact_history.rows() > 0);
    if (mu > 0) CHECK(ca.contact_history.cwiseAbs().maxCoeff() > 0.0);
    CHECK(whole.pressure == resumed.pressure);
    CHECK(whole.energy == resumed.energy);
    CHECK(whole.shear_stress == resumed.shear_stress);
    // Restarting from the final checkpoint is a no-op that rewrites the same file.
    p.output = dir.file("c.h5");
    std::filesystem::copy_file(dir.file("b.h5"), dir.file("c.h5"));
    p.checkpoint = dir.file("b.ckpt.h5");
    resume_shear(dir.file("b.ckpt.h5"), p, meta);
    check_same_files(dir.file("a.h5"), dir.file("c.h5"));
  }
}

TEST_CASE("shear: a restart with other parameters, or of another protocol, is refused by name") {
  test::scratch_dir dir;
  const auto start = test::small_start();
  auto p = shear_setup(0.3);
  p.output = dir.file("a.h5");
  p.control.stop_after_steps = 10;
  run_shear(start, p, {});
  auto q = p;
  q.shear_rate = 3e-3;
  CHECK_THROWS_WITH_AS(resume_shear(dir.file("a.ckpt.h5"), q, {}), doctest::Contains("shear_rate (--rate) = 0.003"),
                       std::invalid_argument);
  q = p;
  q.contact.friction = 0.0;
  CHECK_THROWS_WITH_AS(resume_shear(dir.file("a.ckpt.h5"), q, {}), doctest::Contains("friction"), std::invalid_argument);
  fdt_parameters f;
  f.output = dir.file("f.h5");
  CHECK_THROWS_WITH_AS(resume_fdt(dir.file("a.ckpt.h5"), f, {}), doctest::Contains("protocol = 'shear'"),
                       std::invalid_argument);
}

namespace {

fdt_parameters fdt_setup(double friction, const io::loaded_packing& start) {
  fdt_parameters p;
  p.contact.friction = friction;
  p.shear_rate = 1e-3;
  const double dt = choose_time_step(0.0, start.state, start.box, p.contact);
  const double per_step = p.shear_rate * dt;
  p.transient_strain = 150.5 * per_step;  // 151 steps
  p.window_strain = 239.5 * per_step;     // 240 steps: interval 30, 8 lags
  p.lags = 8;
  p.origins = 3;
  p.forces = {2e-3, 4e-3};
  p.twin = true;
  p.seed = 4;
  p.analysis.window.t_min = 0.0;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  p.health.every = 50;
  return p;
}

}  // namespace

TEST_CASE("fdt: stopped inside the transient, the branches and the unperturbed window, restarts end bit-identical") {
  for (const double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    test::scratch_dir dir;
    const auto start = test::small_start();
    auto p = fdt_setup(mu, start);
    p.output = dir.file("a.h5");
    const auto whole = run_fdt(start, p, {});
    CHECK_FALSE(whole.interrupted);
    CHECK(whole.steps_total == 151 + 3 * 240 * 3);

    // Stops after 100 (transient), then every 331 steps: inside branches of both forces and
    // inside unperturbed windows, at varying steps within them.
    p.output = dir.file("b.h5");
    p.control.stop_after_steps = 100;
    auto part = run_fdt(start, p, {});
    CHECK(part.interrupted);
    int restarts = 0;
    while (part.interrupted) {
      p.control.stop_after_steps = 331;
      part = resume_fdt(dir.file("b.ckpt.h5"), p, {});
      ++restarts;
    }
    CHECK(restarts == 7);
    CHECK(part.steps_total == whole.steps_total);
    check_same_files(dir.file("a.h5"), dir.file("b.h5"));
    check_same_checkpoint(io::read_checkpoint(dir.file("a.ckpt.h5")), io::read_checkpoint(dir.file("b.ckpt.h5")));
    REQUIRE(whole.per_force.size() == 2);
    REQUIRE(part.per_force.size() == 2);
    for (std::size_t j = 0; j < 2; ++j)
      for (std::size_t c = 0; c < whole.per_force[j].fdt.components.size(); ++c) {
        const auto& t0 = whole.per_force[j].fdt.components[c].temperature;
        const auto& t1 = part.per_force[j].fdt.components[c].temperature;
        CHECK((t0.value == t1.value || (std::isnan(t0.value) && std::isnan(t1.value))));
        CHECK((t0.error == t1.error || (std::isnan(t0.error) && std::isnan(t1.error))));
      }
  }
}

TEST_CASE("fdt: a restart with another force list is refused naming the field") {
  test::scratch_dir dir;
  const auto start = test::small_start();
  auto p = fdt_setup(0.0, start);
  p.output = dir.file("a.h5");
  p.control.stop_after_steps = 200;
  run_fdt(start, p, {});
  auto q = p;
  q.forces = {2e-3};
  CHECK_THROWS_WITH_AS(resume_fdt(dir.file("a.ckpt.h5"), q, {}), doctest::Contains("forces (--force)"),
                       std::invalid_argument);
  q = p;
  q.seed = 5;
  CHECK_THROWS_WITH_AS(resume_fdt(dir.file("a.ckpt.h5"), q, {}), doctest::Contains("seed"), std::invalid_argument);
}
