// A prepared packing holds its target pressure at rest, above random close packing.
#include <doctest/doctest.h>

#include "edwards/contact/contact_time.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "small_packing.hpp"

using namespace edwards;

TEST_CASE("Packing reaches the target pressure, is jammed and stays there without driving") {
  const double target = 3.45e-4;
  const auto& pk = testing::small_packing(64, target);
  REQUIRE(pk.report.converged);
  CHECK(pk.report.pressure == doctest::Approx(target).epsilon(2e-3));  // the servo's tolerance
  CHECK(pk.report.fraction > 0.64);                                    // above random close packing
  CHECK(pk.report.fraction < 0.70);
  // Frictionless jammed spheres: at least isostatic (z = 6) without rattlers.
  CHECK(pk.report.coordination_no_rattlers >= 6.0);
  // Left alone (frictionless, damped) it must hold the pressure: a mechanically stable packing.
  contact_parameters p;
  const auto tc = hertz_contact_time(pk.state.species_table, p, target);
  with_contact_law(p, [&](auto law) {
    dem_dynamics<pair_force_field<decltype(law)>> md(pk.state, pk.box, pair_force_field<decltype(law)>(law, 0.1),
                                                     default_dt_fraction * tc.contact_time);
    for (int k = 0; k < 5000; ++k) md.step();
    CHECK(measure_pressure_tensor(md.state(), md.box(), md.totals().virial).trace() / 3.0 == doctest::Approx(target).epsilon(1e-2));
    return 0;
  });
}

TEST_CASE("Packing at a target volume fraction") {
  packing_parameters pp;
  pp.grains = 64;
  pp.target_fraction = 0.66;
  const auto pk = prepare_packing(pp);
  CHECK(pk.report.fraction == doctest::Approx(0.66).epsilon(2e-3));
  CHECK(pk.report.pressure > 0.0);
}

// With friction on during the compression the packing jams looser and with fewer contacts than
// without; held at its volume under shear it would lose most of its pressure, which is why the
// sheared servo chooses the volume: afterwards the pressure under shear is the target's.
TEST_CASE("A frictional packing by the sheared servo holds the target pressure under shear") {
  const double target = 3.45e-4;
  packing_parameters pp;
  pp.grains = 64;
  pp.target_pressure = target;
  pp.contact.friction = 0.3;
  pp.shear_servo_strain = 1.0;
  const auto pk = prepare_packing(pp);
  REQUIRE(pk.report.converged);
  CHECK(pk.report.friction == 0.3);
  CHECK(pk.report.servo_strain > 1.0);
  const auto& frictionless = testing::small_packing(64, target);
  CHECK(pk.report.fraction < frictionless.report.fraction - 0.02);
  CHECK(pk.report.coordination < frictionless.report.coordination - 0.5);
  CHECK(pk.report.sheared_pressure > target / 2.0);
  CHECK(pk.report.sheared_pressure < target * 2.0);
  CHECK(pk.report.sheared_pressure_error > 0.0);
  CHECK(pk.report.sheared_pressure_error < 0.5 * pk.report.sheared_pressure);
  CHECK(pk.state.v.isZero());
  CHECK(pk.box.shear_rate() == 0.0);
}

TEST_CASE("Bad packing parameters are refused naming the field") {
  packing_parameters pp;
  pp.grains = 1;
  CHECK_THROWS_WITH(prepare_packing(pp), doctest::Contains("grains"));
  pp = {};
  pp.dt = 50.0;
  CHECK_THROWS_WITH(prepare_packing(pp), doctest::Contains("dt"));
  pp = {};
  pp.shear_servo_strain = -1.0;
  CHECK_THROWS_WITH(prepare_packing(pp), doctest::Contains("shear_servo_strain"));
  pp = {};
  pp.shear_servo_rate = 0.0;
  CHECK_THROWS_WITH(prepare_packing(pp), doctest::Contains("shear_servo_rate"));
}
