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

TEST_CASE("Bad packing parameters are refused naming the field") {
  packing_parameters pp;
  pp.grains = 1;
  CHECK_THROWS_WITH(prepare_packing(pp), doctest::Contains("grains"));
  pp = {};
  pp.dt = 50.0;
  CHECK_THROWS_WITH(prepare_packing(pp), doctest::Contains("dt"));
}
