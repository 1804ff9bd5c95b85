// The blocked-state report on configurations whose answers are known: a compressed simple cubic
// lattice (every grain balanced by symmetry, z = 6), the same with an interstitial rattler, a
// displaced grain, and a chain whose end grains have 1 contact.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/ensembles/blocked_state.hpp"

using namespace edwards;

namespace {

// 3 x 3 x 3 simple cubic lattice of unit spheres, spacing a < 2 (overlap 2 - a), periodic cell 3a.
// A Lees-Edwards offset of one spacing maps the lattice onto itself.
particle_state cubic_lattice(double a, bool with_interstitial) {
  particle_state s;
  s.species_table = {species::sphere("large", 1.0, 1.0), species::sphere("small", 0.714, 1.0)};
  std::vector<int> types(27, 0);
  if (with_interstitial) types.push_back(1);
  s.resize(types);
  int k = 0;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z) s.x.col(k++) = vec3((x + 0.5) * a, (y + 0.5) * a, (z + 0.5) * a);
  // Cube centre: distance a sqrt(3)/2 = 1.7147 from its corners > 1 + 0.714, so no contact.
  if (with_interstitial) s.x.col(27) = vec3(a, a, a);
  return s;
}

}  // namespace

TEST_CASE("A compressed cubic lattice is blocked with z = 6, also under a Lees-Edwards offset of one spacing") {
  const double a = 1.98;
  for (double strain : {0.0, 1.0 / 3.0}) {
    const auto s = cubic_lattice(a, false);
    const lees_edwards_box box(3 * a, 0.0, strain);
    const auto r = report_blocked_state(s, box);
    const auto law = hertz_normal{};
    CHECK(r.grains == 27);
    CHECK(r.contacts == 81);
    CHECK(r.mean_coordination == doctest::Approx(6.0));
    CHECK(r.mean_coordination_without_rattlers == doctest::Approx(6.0));
    CHECK(r.rattlers == 0);
    CHECK(r.mean_contact_force == doctest::Approx(law.evaluate(2 - a, 0.5).force));
    CHECK(r.energy == doctest::Approx(81 * law.evaluate(2 - a, 0.5).energy));
    CHECK(r.max_force_ratio < 1e-12);  // balanced by symmetry, to round-off
    CHECK(r.unbalanced_fraction == 0.0);
    CHECK(r.blocked());
    CHECK(r.backbone_contacts == 81);
    CHECK(r.jammed());  // 81 >= 3 (27 - 1) + 1 = 79
  }
}

TEST_CASE("A balanced periodic chain is blocked but not jammed: every grain a rattler, no rigid network") {
  // Grains on a line with the cell's period: two contacts each, balanced by symmetry.
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0)};
  s.resize({0, 0, 0});
  const double a = 1.98;
  for (int k = 0; k < 3; ++k) s.x.col(k) = vec3((k + 0.5) * a, 1.5 * a, 1.5 * a);
  const auto r = report_blocked_state(s, lees_edwards_box(3 * a));
  CHECK(r.contacts == 3);
  CHECK(r.blocked());
  CHECK(r.rattlers == 3);
  CHECK(r.backbone_contacts == 0);
  CHECK_FALSE(r.jammed());
}

TEST_CASE("An interstitial grain without contacts is a rattler and counts as balanced") {
  const double a = 1.98;
  const auto s = cubic_lattice(a, true);
  const auto r = report_blocked_state(s, lees_edwards_box(3 * a));
  CHECK(r.grains == 28);
  CHECK(r.rattlers == 1);
  CHECK(r.mean_coordination == doctest::Approx(2.0 * 81 / 28));
  CHECK(r.mean_coordination_without_rattlers == doctest::Approx(6.0));
  CHECK(r.blocked());
  CHECK(r.jammed());  // the rattler is left out of the count
}

TEST_CASE("A displaced grain unbalances itself and its six neighbours") {
  const double a = 1.98;
  auto s = cubic_lattice(a, false);
  s.x(0, 13) += 0.003;  // the centre grain, along x: its +-x contacts change, the others tilt
  const auto r = report_blocked_state(s, lees_edwards_box(3 * a), hertz_normal{}, 1e-3);
  CHECK(r.unbalanced_fraction == doctest::Approx(7.0 / 27.0));
  CHECK(r.max_force_ratio > 0.1);
  CHECK_FALSE(r.blocked());
}

TEST_CASE("Peeling rattlers cascades: a chain and a tetrahedral star are all rattlers") {
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0)};
  s.resize({0, 0, 0, 0, 0});
  // A centre with four neighbours at tetrahedral positions: each outer grain has 1 contact, so it
  // goes first, then the centre is left with none.
  const double d = 1.99;
  s.x.col(0) = vec3(10, 10, 10);
  const double c = d / std::sqrt(3.0);
  s.x.col(1) = vec3(10 + c, 10 + c, 10 + c);
  s.x.col(2) = vec3(10 + c, 10 - c, 10 - c);
  s.x.col(3) = vec3(10 - c, 10 + c, 10 - c);
  s.x.col(4) = vec3(10 - c, 10 - c, 10 + c);
  const auto r = report_blocked_state(s, lees_edwards_box(30.0));
  CHECK(r.contacts == 4);
  CHECK(r.rattlers == 5);
  CHECK(r.mean_coordination_without_rattlers == 0.0);
  // The centre is balanced by symmetry, the four outer grains carry one contact force each.
  CHECK(r.unbalanced_fraction == doctest::Approx(4.0 / 5.0));
  CHECK(r.max_force_ratio == doctest::Approx(1.0));
}

TEST_CASE("Bad tolerance is refused") {
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0)};
  s.resize({0});
  CHECK_THROWS_AS((void)report_blocked_state(s, lees_edwards_box(10.0), hertz_normal{}, 0.0), std::invalid_argument);
}
