// The response perturbation: magnitude f per grain, zero net force, switching on and off,
// composition with the contact forces.
#include <doctest/doctest.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/observables/response.hpp"

using namespace edwards;

namespace {

particle_state grains(int n_a, int n_b) {
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 1.0), species::sphere("b", 0.35, 1.0)};
  std::vector<int> types(static_cast<std::size_t>(n_a), 0);
  types.insert(types.end(), static_cast<std::size_t>(n_b), 1);
  s.resize(types);
  for (Eigen::Index i = 0; i < s.n(); ++i) s.x.col(i) = vec3(1.5 * static_cast<double>(i) + 0.5, 2.0, 2.0);
  return s;
}

}  // namespace

TEST_CASE("The perturbation has magnitude f on every signed grain and zero total") {
  auto s = grains(10, 7);
  const lees_edwards_box box(40.0);
  const double f = 1.7e-5;
  perturbation_force p;
  const auto eps = balanced_signs(s, 3, 0);
  p.set(f, 0, eps, 100);
  s.f.setZero();
  CHECK(p.accumulate(s, box, 0.01, 99).contacts == 0);
  CHECK(s.f.isZero(0.0));  // not yet switched on
  const auto totals = p.accumulate(s, box, 0.01, 100);
  CHECK(totals.energy == 0.0);
  CHECK(totals.virial.isZero(0.0));
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    CHECK(s.f(0, i) == doctest::Approx(f * eps[static_cast<std::size_t>(i)]));
    CHECK(s.f(1, i) == 0.0);
    CHECK(s.f(2, i) == 0.0);
  }
  CHECK(std::abs(s.f.rowwise().sum()(0)) < 1e-12 * f);
  p.clear();
  s.f.setZero();
  p.accumulate(s, box, 0.01, 200);
  CHECK(s.f.isZero(0.0));
}

TEST_CASE("Along x and z at once, each axis gets f times its own signs and a zero total") {
  auto s = grains(10, 7);
  const lees_edwards_box box(40.0);
  const double f = 2.6e-5;
  const auto ex = balanced_signs(s, 3, 0), ez = balanced_signs(s, 4, 0);
  CHECK(ex != ez);
  perturbation_force p;
  p.set(f, {{0, ex}, {2, ez}}, 0);
  REQUIRE(p.axes().size() == 2);
  CHECK(p.axis() == 0);
  CHECK(p.signs() == ex);
  s.f.setZero();
  p.accumulate(s, box, 0.01, 0);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    CHECK(s.f(0, i) == doctest::Approx(f * ex[static_cast<std::size_t>(i)]));
    CHECK(s.f(1, i) == 0.0);
    CHECK(s.f(2, i) == doctest::Approx(f * ez[static_cast<std::size_t>(i)]));
  }
  CHECK(s.f.rowwise().sum().cwiseAbs().maxCoeff() < 1e-12 * f);
  // Refused: an axis twice, signs of unequal length, a net force along the second axis.
  CHECK_THROWS_AS(p.set(f, {{0, ex}, {0, ez}}, 0), std::invalid_argument);
  CHECK_THROWS_AS(p.set(f, {{0, ex}, {2, {1.0, -1.0}}}, 0), std::invalid_argument);
  auto net = ez;
  net[0] = -net[0];
  CHECK_THROWS_AS(p.set(f, {{0, ex}, {2, net}}, 0), std::invalid_argument);
  CHECK_THROWS_AS(p.set(f, std::vector<perturbed_axis>{}, 0), std::invalid_argument);
}

TEST_CASE("Bad perturbations are refused") {
  auto s = grains(2, 2);
  const lees_edwards_box box(40.0);
  perturbation_force p;
  CHECK_THROWS_AS(p.set(1e-5, 0, {1.0, 1.0, -1.0, 0.0}, 0), std::invalid_argument);  // net force
  CHECK_THROWS_AS(p.set(1e-5, 3, {1.0, -1.0}, 0), std::invalid_argument);
  p.set(1e-5, 2, {1.0, -1.0}, 0);
  CHECK_THROWS_AS(p.accumulate(s, box, 0.01, 0), std::invalid_argument);  // 2 signs for 4 grains
}

TEST_CASE("The perturbation composes with the contact forces") {
  using law_t = granular_law<hertz_normal, no_damping, frictionless>;
  auto s = grains(2, 2);
  s.x.col(1) = s.x.col(0) + vec3(0.95, 0.0, 0.0);  // grains 0 and 1 overlap by 0.05
  const lees_edwards_box box(40.0);
  pair_force_field<law_t> contacts(law_t{hertz_normal::from_material(1.0, 0.2), {}, {}}, 0.1);
  particle_state alone = s;
  alone.f.setZero();
  const auto only_contacts = contacts.accumulate(alone, box, 0.01, 5);

  const std::vector<double> eps = {1.0, -1.0, -1.0, 1.0};
  composite_field<pair_force_field<law_t>, perturbation_force> both{{contacts, perturbation_force{}}};
  std::get<1>(both.fields).set(0.01, 0, eps, 0);
  s.f.setZero();
  const auto totals = both.accumulate(s, box, 0.01, 5);
  CHECK(totals.contacts == only_contacts.contacts);
  CHECK(totals.energy == doctest::Approx(only_contacts.energy));
  for (Eigen::Index i = 0; i < s.n(); ++i)
    CHECK(s.f(0, i) == doctest::Approx(alone.f(0, i) + 0.01 * eps[static_cast<std::size_t>(i)]));
}
