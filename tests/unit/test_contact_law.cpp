// Two-grain contacts against closed forms: Hertz force and energy, Mindlin history rotation,
// the Coulomb cap, damping signs, torques.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/forces/pair_force_field.hpp"

using namespace edwards;

namespace {

// Two grains of radii r1, r2 along x with overlap delta, in a box large enough to be open.
particle_state two_grains(double r1, double r2, double delta) {
  particle_state s;
  s.species_table = {species::sphere("a", r1, 1.0), species::sphere("b", r2, 1.0)};
  s.resize({0, 1});
  s.x.col(0) = vec3(10.0, 10.0, 10.0);
  s.x.col(1) = vec3(10.0 + r1 + r2 - delta, 10.0, 10.0);
  return s;
}

contact_geometry geometry_of(double delta, double r1, double r2) {
  contact_geometry g{};
  g.n = vec3::UnitX();
  g.delta = delta;
  g.r_i = r1;
  g.r_j = r2;
  g.r_eff = r1 * r2 / (r1 + r2);
  g.m_eff = 1.0;
  g.v_n = 0.0;
  g.v_t = vec3::Zero();
  g.dt = 0.01;
  return g;
}

}  // namespace

TEST_CASE("Hertz force and energy of two grains match the closed form") {
  const double r1 = 1.0, r2 = 0.714, delta = 0.01;
  auto s = two_grains(r1, r2, delta);
  const lees_edwards_box box(20.0);
  using law_t = granular_law<hertz_normal, no_damping, frictionless>;
  pair_force_field<law_t> field(law_t{hertz_normal::from_material(1.0, 0.2), {}, {}}, 0.1);
  s.f.setZero();
  const auto totals = field.accumulate(s, box, 0.01, 0);
  const double k_n = 4.0 / (3.0 * 0.8);
  const double r_eff = r1 * r2 / (r1 + r2);
  const double expected = k_n * std::sqrt(r_eff) * std::pow(delta, 1.5);
  // Grain 1 sits at +x of grain 0, so grain 0 is pushed towards -x.
  CHECK(s.f(0, 0) == doctest::Approx(-expected).epsilon(1e-12));
  CHECK(s.f(0, 1) == doctest::Approx(expected).epsilon(1e-12));
  CHECK(std::abs(s.f(1, 0)) < 1e-15);
  CHECK(totals.energy == doctest::Approx(0.4 * k_n * std::sqrt(r_eff) * std::pow(delta, 2.5)).epsilon(1e-12));
  CHECK(totals.contacts == 1);
  // The paper's form: (2/3) k_n R^(1/2) w^(3/2), k_n = 4G/(1-nu), R = 2 R_eff, w = delta/2.
  const double paper = 2.0 / 3.0 * (4.0 / 0.8) * std::sqrt(2.0 * r_eff) * std::pow(delta / 2.0, 1.5);
  CHECK(paper == doctest::Approx(expected).epsilon(1e-12));
}

TEST_CASE("Hertz energy is the integral of the force (finite difference)") {
  const auto law = hertz_normal::from_material(1.0, 0.2);
  const double r_eff = 0.4, delta = 0.02, h = 1e-6;
  const double de = (law.evaluate(delta + h, r_eff).energy - law.evaluate(delta - h, r_eff).energy) / (2 * h);
  CHECK(de == doctest::Approx(law.evaluate(delta, r_eff).force).epsilon(1e-8));
  const double df = (law.evaluate(delta + h, r_eff).force - law.evaluate(delta - h, r_eff).force) / (2 * h);
  CHECK(df == doctest::Approx(law.evaluate(delta, r_eff).stiffness).epsilon(1e-8));
}

TEST_CASE("Mindlin spring: history grows by v_t dt, force is -K_t a xi") {
  const auto t = mindlin_coulomb::from_material(1.0, 0.2, 10.0);  // large mu: no sliding
  auto g = geometry_of(0.01, 1.0, 1.0);
  g.v_t = vec3(0.0, 0.2, 0.0);
  const auto nr = hertz_normal::from_material(1.0, 0.2).evaluate(g.delta, g.r_eff);
  mindlin_coulomb::history h;
  const vec3 f1 = t.force(g, nr, nr.force, 0.0, h);
  CHECK(h.xi.y() == doctest::Approx(0.2 * g.dt));
  CHECK(f1.y() == doctest::Approx(-(4.0 / 1.8) * nr.a * 0.2 * g.dt));
  const vec3 f2 = t.force(g, nr, nr.force, 0.0, h);
  CHECK(f2.y() == doctest::Approx(2.0 * f1.y()));
}

TEST_CASE("Mindlin history is rotated into the new tangent plane with its magnitude kept") {
  mindlin_coulomb::history h;
  h.xi = vec3(0.0, 0.03, 0.0);
  // The normal tilts by 30 degrees in the x-y plane: the old xi has a normal component now.
  const double th = std::numbers::pi / 6.0;
  const vec3 n(std::cos(th), std::sin(th), 0.0);
  mindlin_coulomb::rotate_into_tangent_plane(h.xi, n);
  CHECK(std::abs(h.xi.dot(n)) < 1e-15);
  CHECK(h.xi.norm() == doctest::Approx(0.03).epsilon(1e-14));
  CHECK(h.xi.y() > 0.0);
}

TEST_CASE("Coulomb cap: |F_t| never exceeds mu F_n and the spring is reset to match") {
  const double mu = 0.3;
  const auto t = mindlin_coulomb::from_material(1.0, 0.2, mu);
  auto g = geometry_of(0.01, 1.0, 1.0);
  g.v_t = vec3(0.0, 0.0, 5.0);  // a large slip in one step
  const auto nr = hertz_normal::from_material(1.0, 0.2).evaluate(g.delta, g.r_eff);
  mindlin_coulomb::history h;
  const vec3 ft = t.force(g, nr, nr.force, 0.0, h);
  CHECK(ft.norm() == doctest::Approx(mu * nr.force).epsilon(1e-12));
  CHECK(ft.z() < 0.0);  // opposes the slip
  // The stored spring alone reproduces the capped force.
  CHECK((-(4.0 / 1.8) * nr.a * h.xi - ft).norm() < 1e-15);
  // Sliding on: the force stays at the cap.
  const vec3 ft2 = t.force(g, nr, nr.force, 0.0, h);
  CHECK(ft2.norm() == doctest::Approx(mu * nr.force).epsilon(1e-12));
}

TEST_CASE("Viscous damping opposes the normal approach and the tangential slip") {
  contact_parameters p;
  p.friction = 0.5;
  p.damping = "constant";
  p.gamma_n = 0.1;
  p.gamma_t = 0.05;
  with_contact_law(p, [&](auto law) {
    auto g = geometry_of(0.01, 1.0, 1.0);
    g.v_n = -0.01;  // approaching
    g.v_t = vec3(0.0, 1e-4, 0.0);
    typename decltype(law)::history h;
    const auto c = law.evaluate(g, h);
    const auto nr = law.normal.evaluate(g.delta, g.r_eff);
    CHECK(c.force.x() == doctest::Approx(nr.force + 0.1 * 0.01));
    CHECK(c.tangential.y() < -0.05 * 1e-4 * 0.999);
    return 0;
  });
}

TEST_CASE("Torques on both grains are -R n x F_t and balance the tangential pair force") {
  const double r1 = 1.0, r2 = 0.6;
  auto s = two_grains(r1, r2, 0.02);
  s.v(1, 1) = 0.01;  // grain 1 slides along y relative to grain 0
  contact_parameters p;
  p.friction = 0.3;
  p.damping = "none";
  with_contact_law(p, [&](auto law) {
    pair_force_field<decltype(law)> field(law, 0.1);
    const lees_edwards_box box(20.0);
    s.f.setZero();
    s.torque.setZero();
    field.accumulate(s, box, 0.1, 0);
    const vec3 n = vec3(-1.0, 0.0, 0.0);  // from 1 to 0, as seen by grain 0
    const vec3 ft = s.f.col(0) - s.f.col(0).dot(n) * n;
    CHECK(ft.norm() > 0.0);
    CHECK((s.torque.col(0) - (-r1 * n.cross(ft))).norm() < 1e-15);
    CHECK((s.torque.col(1) - (-r2 * n.cross(ft))).norm() < 1e-15);
    CHECK((s.f.col(0) + s.f.col(1)).norm() < 1e-18);
    return 0;
  });
}

TEST_CASE("Out-of-range contact parameters are refused with field, value and range") {
  contact_parameters p;
  p.poisson_ratio = 0.7;
  CHECK_THROWS_WITH(p.validate(), doctest::Contains("poisson_ratio"));
  p = {};
  p.damping = "sticky";
  CHECK_THROWS_WITH(p.validate(), doctest::Contains("accepted"));
}
