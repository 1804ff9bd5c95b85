// With mu = 0 and no damping the granular dynamics is Hamiltonian: velocity Verlet must keep the
// total energy (kinetic + Hertz) bounded, with no secular drift, over 10^5 steps.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/contact/contact_time.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/protocols/measure.hpp"
#include "small_packing.hpp"

using namespace edwards;

TEST_CASE("Energy is conserved to 1e-3 relative, without drift, over 1e5 steps (mu = 0, no damping)") {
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
  const auto tc = hertz_contact_time(s.species_table, p, pk.report.pressure);
  const double dt = default_dt_fraction * tc.contact_time;
  with_contact_law(p, [&](auto law) {
    dem_dynamics<pair_force_field<decltype(law)>> md(s, pk.box, pair_force_field<decltype(law)>(law, 0.2), dt);
    const auto total = [&] { return kinetic_energy(md.state()) + md.totals().energy; };
    const double e0 = total();
    double worst = 0.0, drift_early = 0.0, drift_late = 0.0;
    constexpr int steps = 100000;
    for (int k = 1; k <= steps; ++k) {
      md.step();
      const double rel = (total() - e0) / e0;
      worst = std::max(worst, std::abs(rel));
      if (k <= steps / 10) drift_early += rel;
      if (k > steps - steps / 10) drift_late += rel;
    }
    // Velocity Verlet conserves a shadow energy; the true one oscillates with relative amplitude
    // about (omega dt)^2 / 8 per contact, omega dt = pi / 50 at dt = t_c / 50, i.e. 5e-4. Stated
    // bound: 1e-3 of the total at any step.
    MESSAGE("largest relative energy error ", worst, ", drift ", (drift_late - drift_early) / (steps / 10));
    CHECK(worst < 1e-3);
    // No secular drift: the mean error of the last tenth is within 1e-5 of the first tenth's
    // (an integrator with a drift, e.g. forward Euler, fails this by orders of magnitude).
    CHECK(std::abs(drift_late - drift_early) / (steps / 10) < 1e-5);
    return 0;
  });
}
