// The LAMMPS backend (modules/lammps) against the native engine on the same packing: forces,
// trajectories, the perturbing force, an Einstein-relation measurement; its laziness; its input
// checks. The convention differences are bridged as tests/oracle does (docs/lammps.md).
#include <doctest/doctest.h>

#include <cstdlib>

#include "backend_support.hpp"
#include "edwards/lammps/lammps_dynamics.hpp"

using namespace edwards;
using namespace edwards::backend_test;

namespace {

constexpr double rate = 1e-4;

lammps_options options_for(double mu, bool damped, bool every_step) {
  lammps_options o;
  o.contact = law(mu, damped);
  o.dt = dt;
  o.skin = 0.2;
  o.reneighbor_every_step = every_step;
  return o;
}

observation look(const lammps_dynamics& d) { return {d.state(), d.box(), nullptr, d.step_count(), d.time()}; }

template <class Md>
observation look_native(const Md& md) {
  return {md.state(), md.box(), nullptr, md.step_count(), md.time()};
}

}  // namespace

TEST_CASE("the backend models the dynamics concept and runs lazily: batched steps give the same bits") {
  const auto start = sheared_start(0.0, 1e-3);
  lammps_dynamics one(start.state, start.box, options_for(0.3, true, false));
  lammps_dynamics batch(start.state, start.box, options_for(0.3, true, false));
  CHECK(one.ranks() >= 1);
  for (int k = 0; k < 300; ++k) {
    one.step();
    (void)one.state();  // a gather at every step
  }
  batch.advance(120);
  (void)batch.state();
  batch.advance(180);
  REQUIRE(one.step_count() == 300);
  REQUIRE(batch.step_count() == 300);
  CHECK(one.time() == doctest::Approx(300 * dt));
  CHECK((one.state().x.array() == batch.state().x.array()).all());
  CHECK((one.state().v.array() == batch.state().v.array()).all());
  CHECK((one.state().w.array() == batch.state().w.array()).all());
  CHECK(one.state().id == start.state.id);
  CHECK(one.box().strain() == doctest::Approx(300 * dt * 1e-3));
  // Every grain in the cube, as dem_dynamics keeps them.
  CHECK(one.state().x.minCoeff() >= 0.0);
  CHECK(one.state().x.maxCoeff() < one.box().length());
  // Totals for the energy and pressure observables: contacts exist, the pressure is positive.
  CHECK(one.totals().contacts > 0);
  CHECK(one.totals().energy > 0.0);
  CHECK(one.totals().virial.trace() > 0.0);
  CHECK(one.contact_numbers().size() == start.state.size());
}

TEST_CASE("the state is gathered only when an observable samples, and steps between samples run as one run") {
  const auto start = sheared_start(0.0, 1e-3);
  lammps_dynamics d(start.state, start.box, options_for(0.0, true, false));
  const auto runs0 = d.run_count();  // the setup run
  CHECK(runs0 == 1);
  CHECK(d.gather_count() == 0);
  msd b(100, 0);
  b.add_origin(look(d));
  CHECK(d.gather_count() == 1);
  for (int k = 1; k <= 1000; ++k) {
    d.step();
    if (k % 100 == 0) b.sample(look(d));
  }
  CHECK(d.gather_count() == 11);           // the origin and ten samples
  CHECK(d.run_count() == runs0 + 10);      // one run of 100 steps per sample
  (void)d.state();
  (void)d.totals();
  CHECK(d.gather_count() == 11);           // cached at the same step
  CHECK(b.result().front().samples() == 11);
}

TEST_CASE("LAMMPS runs on the ranks mpirun started (domain decomposition), or on one") {
  // OpenMPI's mpirun tells each process the size of its world; without mpirun there is one rank.
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const int expected = size ? std::atoi(size) : 1;
  const auto start = sheared_start(0.0, rate);
  const lammps_dynamics lmp(start.state, start.box, options_for(0.0, false, false));
  CHECK(lmp.ranks() == expected);
  CHECK(lmp.rank() >= 0);
  CHECK(lmp.rank() < expected);
  MESSAGE(fmt::format("rank {} of {}", lmp.rank(), lmp.ranks()));
}

TEST_CASE("step-0 contact forces agree with the native engine to 1e-10 of the contact-force scale") {
  const auto start = sheared_start(0.3, rate);
  const auto scale = force_scale(start.state, start.box);
  for (const double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    const lammps_dynamics lmp(start.state, start.box, options_for(mu, false, true));
    particle_state s = start.state;
    with_contact_law(law(mu, false), [&](auto l) {
      pair_force_field<decltype(l)> field(l, 0.2);
      // LAMMPS' setup does not advance the tangential history: an evaluation with dt = 0 here.
      field.accumulate(s, start.box, 0.0, 0);
      return 0;
    });
    const double worst = worst_relative(s.f, lmp.state().f, scale);
    MESSAGE(fmt::format("mu = {}: max |dF| / sum |F_contact| = {:.2e}", mu, worst));
    CHECK(worst < 1e-10);
    CHECK(lmp.state().torque.norm() == 0.0);  // no history yet, no damping: no torque
    // The virial of LAMMPS' forces against ours (symmetric part), relative to its trace.
    const auto& ours = with_contact_law(law(mu, false), [&](auto l) {
      particle_state c = start.state;
      return pair_force_field<decltype(l)>(l, 0.2).accumulate(c, start.box, 0.0, 0);
    });
    const Eigen::Matrix3d sym = 0.5 * (ours.virial + ours.virial.transpose());
    CHECK((sym - lmp.totals().virial).norm() < 1e-10 * std::abs(sym.trace()));
    CHECK(lmp.totals().energy == doctest::Approx(ours.energy).epsilon(1e-12));
    CHECK(lmp.totals().contacts == ours.contacts);
  }
}

TEST_CASE("frictionless elastic shear: positions after 1000 steps agree with the native engine to 1e-8") {
  const long steps = 1000;
  const auto start = sheared_start(0.0, rate);
  particle_state native;
  lees_edwards_box native_box;
  with_contact_law(law(0.0, false), [&](auto l) {
    using field_t = pair_force_field<decltype(l)>;
    dem_dynamics<field_t> md(start.state, start.box, field_t(l, 0.2), dt);
    // fix deform sets the tilt at the end of a step: the force of step n sees the strain of
    // step n - 1 in LAMMPS, so our box starts one step behind (docs/lammps.md).
    md.box().set_strain(start.box.strain() - rate * dt);
    for (long k = 0; k < steps; ++k) md.step();
    native = md.state();
    native_box = md.box();
    return 0;
  });
  // Remapping every step (as the oracle deck) and only on reneighbouring steps (the default):
  // the gathered state is brought into the cube either way.
  for (const bool every_step : {true, false}) {
    CAPTURE(every_step);
    lammps_dynamics lmp(start.state, start.box, options_for(0.0, false, every_step));
    lmp.advance(steps);
    const auto g = gap(native, lmp.state(), native_box);
    MESSAGE(fmt::format("reneighbour every step = {}: after {} steps max |dx| = {:.2e}, max |dv| = {:.2e}",
                        every_step, steps, g.x, g.v));
    CHECK(g.x < 1e-8);
    CHECK(g.v < 1e-8 * native_box.velocity_jump());
    CHECK(lmp.box().strain() == doctest::Approx(native_box.strain() + rate * dt).epsilon(1e-12));
    CHECK(lmp.state().image.row(2) == native.image.row(2));
    CHECK(lmp.state().image.row(0) == native.image.row(0));
  }
}

TEST_CASE("the perturbing force applied through LAMMPS (fix external) moves grains as perturbation_force does") {
  const long steps = 600;
  const double f = 2e-4;
  const auto start = sheared_start(0.0, rate);
  const auto eps = balanced_signs(start.state, 3, 0);
  const std::uint64_t on_at = 100;
  particle_state native;
  lees_edwards_box native_box;
  with_contact_law(law(0.0, false), [&](auto l) {
    using field_t = composite_field<pair_force_field<decltype(l)>, perturbation_force>;
    dem_dynamics<field_t> md(start.state, start.box, field_t{{pair_force_field<decltype(l)>(l, 0.2), {}}}, dt);
    md.box().set_strain(start.box.strain() - rate * dt);
    for (std::uint64_t k = 0; k < on_at; ++k) md.step();
    // As the fdt branches switch it on: from this step, added to the forces just computed.
    auto& pf = std::get<1>(md.field().fields);
    pf.set(f, 0, eps, md.step_count());
    pf.accumulate(md.state(), md.box(), dt, md.step_count());
    for (long k = 0; k < steps; ++k) md.step();
    native = md.state();
    native_box = md.box();
    return 0;
  });
  lammps_dynamics lmp(start.state, start.box, options_for(0.0, false, false));
  lmp.advance(on_at);
  lmp.set_perturbation(f, 0, eps, lmp.step_count());
  lmp.advance(static_cast<std::uint64_t>(steps));
  const auto g = gap(native, lmp.state(), native_box);
  // How far the force moved the grains, to show the comparison sees it.
  lammps_dynamics free(start.state, start.box, options_for(0.0, false, false));
  free.advance(on_at + static_cast<std::uint64_t>(steps));
  const auto moved = gap(free.state(), lmp.state(), native_box);
  MESSAGE(fmt::format("perturbed: max |dx| native vs LAMMPS = {:.2e}; displacement by the force = {:.2e}", g.x, moved.x));
  CHECK(moved.x > 1e-3);
  CHECK(g.x < 1e-8);
  // The forces LAMMPS reports include the perturbation, as the native state's do.
  const auto scale = force_scale(native, native_box);
  std::vector<double> floor_scale(scale.size());
  for (std::size_t i = 0; i < scale.size(); ++i) floor_scale[i] = scale[i] + f;
  CHECK(worst_relative(native.f, lmp.state().f, floor_scale) < 1e-6);
  lmp.clear_perturbation();
  lmp.advance(10);
  CHECK(lmp.step_count() == on_at + static_cast<std::uint64_t>(steps) + 10);
}

TEST_CASE("an Einstein-relation run of a few origins gives the same T_dyn through either dynamics") {
  // Frictionless and viscous (a sheared steady state), at a rate where a window is a few
  // thousand steps; 6 origins of strain 0.1 each.
  const double fast = 1e-3;
  const auto start = sheared_start(0.3, fast);
  fdt_plan plan;
  plan.transient = 2500;
  plan.window = 5000;
  plan.interval = 250;
  plan.gap = 1000;
  plan.origins = 6;
  plan.force = 1e-4;
  const auto native = with_contact_law(law(0.0, true), [&](auto l) {
    using field_t = composite_field<pair_force_field<decltype(l)>, perturbation_force>;
    dem_dynamics<field_t> md(start.state, start.box, field_t{{pair_force_field<decltype(l)>(l, 0.2), {}}}, dt);
    md.box().set_strain(start.box.strain() - fast * dt);
    auto& pf = std::get<1>(md.field().fields);
    return sequential_fdt(
        md, plan,
        [&](double f, const std::vector<double>& eps, std::uint64_t at) {
          pf.set(f, 0, eps, at);
          pf.accumulate(md.state(), md.box(), dt, at);
        },
        [&] { pf.clear(); }, [](const auto& d) { return look_native(d); });
  });
  lammps_dynamics lmp(start.state, start.box, options_for(0.0, true, false));
  const auto through_lammps = sequential_fdt(
      lmp, plan,
      [&](double f, const std::vector<double>& eps, std::uint64_t at) { lmp.set_perturbation(f, 0, eps, at); },
      [&] { lmp.clear_perturbation(); }, [](const lammps_dynamics& d) { return look(d); });
  REQUIRE(native.components.size() == through_lammps.components.size());
  for (std::size_t c = 0; c < native.components.size(); ++c) {
    const auto& a = native.components[c].temperature;
    const auto& b = through_lammps.components[c].temperature;
    MESSAGE(fmt::format("{}: T_dyn native = {:.4g} +- {:.2g}, LAMMPS = {:.4g} +- {:.2g}", native.components[c].name,
                        a.value, a.error, b.value, b.error));
    REQUIRE(std::isfinite(a.value));
    REQUIRE(std::isfinite(b.value));
    CHECK(a.error > 0.0);
    CHECK(b.error > 0.0);
    CHECK(std::abs(a.value - b.value) <= 2.0 * std::hypot(a.error, b.error));
  }
}

TEST_CASE("bad input is refused with the field, the value and the accepted range") {
  const auto start = sheared_start(0.0, rate);
  auto o = options_for(0.0, false, false);
  o.contact.damping = "constant";
  CHECK_THROWS_WITH_AS(lammps_dynamics(start.state, start.box, o),
                       doctest::Contains("contact.damping = 'constant' (accepted: none, viscoelastic"),
                       std::invalid_argument);
  o = options_for(0.0, false, false);
  o.dt = 0.0;
  CHECK_THROWS_WITH_AS(lammps_dynamics(start.state, start.box, o), doctest::Contains("dt = 0 (accepted: > 0"),
                       std::invalid_argument);
  o.dt = dt;
  o.contact.friction = -1.0;
  CHECK_THROWS_WITH_AS(lammps_dynamics(start.state, start.box, o), doctest::Contains("friction"), std::invalid_argument);
  lammps_dynamics lmp(start.state, start.box, options_for(0.0, false, false));
  std::vector<double> eps(start.state.size(), 0.0);
  eps[0] = 1.0;
  CHECK_THROWS_WITH_AS(lmp.set_perturbation(1e-4, 0, eps, 0), doctest::Contains("sum of eps = 1.000000 along axis 0"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(lmp.set_perturbation(1e-4, 3, balanced_signs(start.state, 1, 0), 0),
                       doctest::Contains("axis = 3 (accepted: 0 = x, 1 = y, 2 = z)"), std::invalid_argument);
  const std::vector<perturbed_axis> twice{{0, balanced_signs(start.state, 1, 0)}, {0, balanced_signs(start.state, 2, 0)}};
  CHECK_THROWS_WITH_AS(lmp.set_perturbation(1e-4, twice, 0), doctest::Contains("axis 0 given twice"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(lmp.set_perturbation(1e-4, 0, {1.0, -1.0}, 0), doctest::Contains("2 perturbation signs for 200"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(lmp.set_parameter("temperature", 1.0), doctest::Contains("accepted: shear_rate, dt"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(lmp.set_parameter("dt", -1.0), doctest::Contains("dt = -1"), std::invalid_argument);
}

TEST_CASE("changing the shear rate between steps: the tilt follows from the step of the change") {
  const auto start = sheared_start(0.0, rate);
  lammps_dynamics lmp(start.state, start.box, options_for(0.0, true, false));
  lmp.advance(200);
  lmp.set_parameter("shear_rate", 1e-3);
  CHECK(lmp.parameter("shear_rate") == 1e-3);
  lmp.advance(300);
  // LAMMPS' tilt, from the backend's escape hatch, against the box: strain 200 dt 1e-4 + 300 dt 1e-3.
  const double expected = (200 * rate + 300 * 1e-3) * dt;
  CHECK(lmp.box().strain() == doctest::Approx(expected).epsilon(1e-12));
  const auto& s = lmp.state();
  // Grains move with the new profile: mean v_y slope over z close to the new rate.
  double szv = 0.0, szz = 0.0;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const double z = s.x(2, i) - 0.5 * lmp.box().length();
    szv += z * s.v(1, i);
    szz += z * z;
  }
  CHECK(szv / szz == doctest::Approx(1e-3).epsilon(0.5));
}
