// With mu = 0 and no damping the granular dynamics is Hamiltonian: velocity Verlet must keep the
// total energy (kinetic + Hertz) bounded, with no secular drift, over 10^5 steps, and its error
// must shrink as dt^2.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/contact/contact_time.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "small_packing.hpp"

using namespace edwards;

namespace {

struct energy_error {
  double worst = 0.0;  // largest |E(t) - E(0)| / E(0)
  double drift = 0.0;  // mean error of the last tenth minus that of the first tenth
};

energy_error run(double dt, int steps) {
  const auto& pk = testing::small_packing();
  particle_state s = pk.state;
  // Thermal agitation with a kinetic energy comparable to the elastic energy, so grains rearrange.
  const counter_rng rng(11);
  const double v0 = std::sqrt(pk.report.energy / (0.5 * s.mass.sum()));
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto z = rng.normal4(0, static_cast<std::uint64_t>(i), rng_stream::velocities);
    s.v.col(i) = v0 * vec3(z.z[0], z.z[1], z.z[2]) / std::sqrt(3.0);
  }
  s.v.colwise() -= s.v.rowwise().mean();  // no drift of the centre of mass
  contact_parameters p;
  p.damping = "none";
  return with_contact_law(p, [&](auto law) {
    dem_dynamics<pair_force_field<decltype(law)>> md(s, pk.box, pair_force_field<decltype(law)>(law, 0.2), dt);
    const auto total = [&] { return measure_energies(md.state(), md.box(), md.totals()).kinetic + md.totals().energy; };
    const double e0 = total();
    energy_error e;
    double early = 0.0, late = 0.0;
    for (int k = 1; k <= steps; ++k) {
      md.step();
      const double rel = (total() - e0) / e0;
      e.worst = std::max(e.worst, std::abs(rel));
      if (k <= steps / 10) early += rel;
      if (k > steps - steps / 10) late += rel;
    }
    e.drift = (late - early) / (steps / 10);
    return e;
  });
}

double default_dt() {
  const auto& pk = testing::small_packing();
  contact_parameters p;
  return default_dt_fraction * hertz_contact_time(pk.state.species_table, p, pk.report.pressure).contact_time;
}

}  // namespace

TEST_CASE("Energy is conserved to 1e-3 relative, without drift, over 1e5 steps (mu = 0, no damping)") {
  const auto e = run(default_dt(), 100000);
  MESSAGE("largest relative energy error ", e.worst, ", drift ", e.drift);
  // Velocity Verlet conserves a shadow energy; the true one oscillates with relative amplitude
  // about (omega dt)^2 / 8 per contact, omega dt = pi / 50 at dt = t_c / 50, i.e. 5e-4.
  // Stated bound: 1e-3 of the total at any step.
  CHECK(e.worst < 1e-3);
  // No secular drift: a drifting integrator's error grows steadily past its oscillation, so the
  // shift between the first and last tenth would be comparable to the largest error. Here it must
  // stay below a quarter of it.
  CHECK(std::abs(e.drift) < 0.25 * e.worst);
}

TEST_CASE("The energy error is second order in dt") {
  // The same physical time at dt and dt / 2: a second-order scheme cuts the error by 4.
  const double dt = default_dt();
  const auto coarse = run(dt, 20000);
  const auto fine = run(0.5 * dt, 40000);
  MESSAGE("error at dt ", coarse.worst, ", at dt/2 ", fine.worst);
  CHECK(fine.worst < 0.35 * coarse.worst);
  CHECK(fine.worst > 0.15 * coarse.worst);
}

TEST_CASE("At t_c / 25, reproduce's frictionless step, the energy error is bounded and its slow loss negligible") {
  // The frictionless fdt stages of `edwards reproduce` run at twice the default step
  // (reproduce_plan.hpp). The oscillation of the true energy grows as dt^2: its bound is 4 times
  // the default's (measured 1.09e-3 against 2.70e-4). Unlike at t_c / 50, the mean energy also
  // drifts down slowly (-2.7e-4, -5.5e-4, -7.6e-4 of E after 0.5, 1 and 2 x 1e5 steps; at t_c / 50
  // -3e-5 to -7e-5 with no growth): Hertz contacts are not smooth at first touch (F ~ delta^1.5),
  // so the shadow energy Verlet keeps is not exact there. Bound: 1e-3 of E over 1e5 steps, 2,000
  // contact times, while in the sheared runs viscous damping (eta_n = 0.5) removes a grain's relative
  // kinetic energy within a few contact times: the numerical loss is some six orders smaller.
  const auto e = run(2.0 * default_dt(), 100000);
  MESSAGE("largest relative energy error at t_c / 25 ", e.worst, ", drift ", e.drift);
  CHECK(e.worst < 4e-3);
  CHECK(std::abs(e.drift) < 1e-3);
}
