// FIRE to the nearest blocked state: a compressed random packing ends jammed and in force balance
// (the blocked criterion it stops on, checked by an independent evaluation), with E lower than it
// started and far fewer steps than damped dynamics needs (and, FIRE 2.0, than the FIRE 1 it
// replaced); a dilute one ends stress-free; bad parameters are refused by name.
#include <doctest/doctest.h>

#include "edwards/ensembles/blocked_state.hpp"
#include "edwards/ensembles/fire_minimizer.hpp"
#include "relaxed_packing.hpp"

using namespace edwards;

TEST_CASE("FIRE takes a compressed random packing to a jammed blocked state") {
  auto p = testing::random_packing(128, 0.70, 7, 0.3);
  auxiliary_field field;
  field.evaluate(p.state, p.box);
  const double e0 = field.energy();
  const auto r = fire_minimize(p.state, p.box, field);
  MESSAGE("FIRE steps: ", r.steps, ", max |F_a| / <f> ", r.max_force_ratio);
  REQUIRE(r.converged);
  // Measured: FIRE 2.0 with dt_max = 3 / sqrt(kappa) 883 steps; 2 / sqrt(kappa) 917; 0.5 / sqrt(kappa)
  // 2,235; FIRE 1 with 0.5 / sqrt(kappa), the defaults before it, 3,905. The bound (about 30 % above
  // for other compilers' rounding) catches a change that loses the gain.
  CHECK(r.steps <= 1200);
  CHECK_FALSE(r.stress_free);
  CHECK(r.energy < e0);
  CHECK(r.energy > 0.0);
  CHECK(r.max_force_ratio <= 5e-4);
  // An independent evaluation (its own neighbour list) agrees that the state is blocked and jammed.
  const auto rep = report_blocked_state(p.state, p.box, hertz_normal{}, 1e-3);
  CHECK(rep.blocked());
  CHECK(rep.jammed());
  CHECK(rep.energy == doctest::Approx(r.energy).epsilon(1e-9));
  CHECK(p.state.v.isZero());
  // The field's records are of the final state (its steps record nothing: evaluate_descent).
  CHECK(field.contacts().size() == rep.contacts);
  CHECK(field.totals().contacts == rep.contacts);
  CHECK(field.hessian_bound() > 0.0);
  CHECK(field.energy() == r.energy);

  // Damped dynamics (the sampler at T* = 1e-14, as relaxed_packing.hpp uses it) for as many steps
  // is still short of the criterion: the reason the quench has FIRE behind it.
  const auto damped = testing::relaxed_packing(128, 0.70, 7, 0.3, static_cast<long>(r.steps));
  CHECK(report_blocked_state(damped.state, damped.box).max_force_ratio > 1e-3);
}

TEST_CASE("FIRE takes a dilute configuration to a stress-free one") {
  auto p = testing::random_packing(64, 0.45, 3);
  auxiliary_field field;
  field.evaluate(p.state, p.box);
  const double e0 = field.energy();
  REQUIRE(e0 > 0.0);  // it starts with overlaps
  const auto r = fire_minimize(p.state, p.box, field);
  CHECK(r.converged);
  CHECK(r.stress_free);
  CHECK(r.energy < 1e-12 * e0);
  CHECK(r.steps < 50000);
}

TEST_CASE("FIRE refuses bad parameters by name") {
  auto p = testing::random_packing(16, 0.6, 1);
  auxiliary_field field;
  fire_parameters bad;
  bad.force_tolerance = 0.0;
  CHECK_THROWS_WITH(fire_minimize(p.state, p.box, field, bad), doctest::Contains("force_tolerance"));
  bad = {};
  bad.dt_shrink = 1.5;
  CHECK_THROWS_WITH(fire_minimize(p.state, p.box, field, bad), doctest::Contains("dt_shrink"));
  bad = {};
  bad.max_steps = 0;
  CHECK_THROWS_WITH(fire_minimize(p.state, p.box, field, bad), doctest::Contains("max_steps"));
  bad = {};
  bad.dt_min_factor = 0.0;
  CHECK_THROWS_WITH(fire_minimize(p.state, p.box, field, bad), doctest::Contains("dt_min_factor = 0"));
  bad.dt_min_factor = 1.5;
  CHECK_THROWS_WITH(fire_minimize(p.state, p.box, field, bad), doctest::Contains("accepted: (0, 1]"));
}

TEST_CASE("FIRE's map is a function of x0 alone") {
  // The exchange's detailed balance needs it: from the same x0, with a field that evaluated
  // another state before, the same end state, bit for bit.
  auto p = testing::random_packing(128, 0.70, 7, 0.3);
  const auto x0 = p.state.x;
  auto b = p, c = p;
  auxiliary_field fb, fc;
  const auto rb = fire_minimize(b.state, b.box, fb);
  auto other = testing::random_packing(128, 0.70, 8, 0.3);
  fc.evaluate(other.state, other.box);
  const auto rc = fire_minimize(c.state, c.box, fc);
  CHECK(rb.steps == rc.steps);
  CHECK(rb.energy == rc.energy);
  CHECK(b.state.x == c.state.x);
  CHECK(c.state.x != x0);
}
