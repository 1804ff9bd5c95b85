// The response loop end to end on free grains: the observable draws the signs, the force term
// applies them inside the integrator, and chi_s(t) comes out as the closed form t^2 / (2 m_s)
// (velocity Verlet is exact for a constant force on a grain starting at rest).
#include <doctest/doctest.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/response.hpp"

using namespace edwards;

TEST_CASE("Free grains under f eps_i: chi_s = t^2 / (2 m_s), MSD = (f t^2 / 2 m_s)^2") {
  using law_t = granular_law<hertz_normal, no_damping, frictionless>;
  using field_t = composite_field<pair_force_field<law_t>, perturbation_force>;
  particle_state s;
  s.species_table = {species::sphere("large", 1.0, 1.0), species::sphere("small", 0.7, 1.0)};
  s.resize({0, 1, 0, 1, 0, 1, 0, 1});
  for (Eigen::Index i = 0; i < s.n(); ++i) s.x.col(i) = vec3(1.0, 2.5 * static_cast<double>(i) + 1.0, 10.0);
  const lees_edwards_box box(20.0);
  field_t field{{pair_force_field<law_t>(law_t{hertz_normal::from_material(1.0, 0.2), {}, {}}, 0.1), {}}};
  dem_dynamics<field_t> run(s, box, field, 0.02);

  const double f = 0.05;
  const std::uint64_t every = 5;
  response chi(f, 17, every);
  msd b(every);
  auto observe = [&] { return observation{run.state(), run.box(), &run.totals(), run.step_count(), run.time()}; };
  for (int k = 0; k < 10; ++k) run.step();  // t_w = 10 steps; the grains are still at rest
  const auto o = chi.add_origin(observe());
  b.add_origin(observe());
  std::get<1>(run.field().fields).set(f, chi.axis(), chi.signs(o), run.step_count());
  run.compute_forces();  // so the force acts from the first half-kick after t_w (frictionless: no history)
  for (int k = 0; k < 200; ++k) {
    run.step();
    chi.sample(observe());
    b.sample(observe());
  }
  const auto& rec = chi.per_origin().at(0);
  const auto& msd_rec = b.per_origin().at(0);
  REQUIRE(rec.samples() == 41);
  for (Eigen::Index lag = 0; lag < rec.samples(); ++lag) {
    const double t = rec.time[static_cast<std::size_t>(lag)];
    for (Eigen::Index sp = 0; sp < 2; ++sp) {
      const double m = s.species_table[static_cast<std::size_t>(sp)].mass;
      CHECK(rec.values(lag, sp) == doctest::Approx(t * t / (2.0 * m)).epsilon(1e-9));
      const double dx = f * t * t / (2.0 * m);
      CHECK(msd_rec.values(lag, sp) == doctest::Approx(dx * dx).epsilon(1e-9));
    }
  }
}
