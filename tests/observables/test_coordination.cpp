// Contacts and rattlers on a hand-made cluster (including a grain that becomes a rattler only
// after its neighbour is removed), and the contact search against brute force.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/contact/granular_law.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/observables/coordination.hpp"

using namespace edwards;

namespace {

// Unit spheres, all overlaps 0.1 (centre distance 1.9): an octahedron (each vertex touches its
// four neighbours, not the opposite one at 2.69), B on a face touching three vertices, C touching
// only B, A over an edge touching two vertices, D alone. Grains 0-5 octahedron, 6 B, 7 C, 8 A, 9 D.
particle_state cluster(const vec3& centre, const lees_edwards_box& box) {
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0)};
  s.resize(std::vector<int>(10, 0));
  const double r = 1.9 / std::sqrt(2.0);
  const vec3 local[10] = {
      {r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r},
      {r, r, r},                                                 // B: sqrt(2) r = 1.9 from +x, +y, +z
      vec3(r, r, r) + 1.9 * vec3(1, 1, 1).normalized(),          // C: 1.9 from B only
      {-1.8352, -1.8352, 0.0},                                   // A: 1.9 from -x and -y
      {4.0, -4.0, 4.0}};                                         // D
  for (Eigen::Index i = 0; i < 10; ++i) {
    s.x.col(i) = centre + local[i];
    box.wrap(s.x.col(i), s.v.col(i), s.image.col(i));
  }
  return s;
}

}  // namespace

TEST_CASE("A cluster with rattlers, removed iteratively") {
  // Open box, and the same cluster straddling the x, y and sheared z faces.
  const lees_edwards_box open_box(30.0), sheared(12.0, 0.2, 0.31);
  for (const auto& [box, centre] : {std::pair{open_box, vec3(15, 15, 15)}, std::pair{sheared, vec3(0.3, 11.8, 0.2)}}) {
    const auto s = cluster(centre, box);
    const auto z = coordination_numbers(s, box);
    CHECK(z == std::vector<int>{5, 5, 5, 5, 5, 4, 4, 1, 2, 0});
    const auto pairs = contact_pairs(s, box);
    CHECK(pairs.size() == 18);
    const auto rattler = find_rattlers(s.size(), pairs);
    // A, C and D fall below 4 at once; B (4 contacts) only after C is gone.
    CHECK(rattler == std::vector<bool>{false, false, false, false, false, false, true, true, true, true});
    const auto c = measure_coordination(s.size(), pairs);
    CHECK(c.z == doctest::Approx(3.6));
    CHECK(c.rattlers == 4);
    CHECK(c.z_no_rattlers == doctest::Approx(4.0));  // the bare octahedron
  }
  // A lower threshold keeps more grains: with 2, only C and D go, then nothing else.
  const auto s = cluster(vec3(15, 15, 15), open_box);
  const auto c2 = measure_coordination(s.size(), contact_pairs(s, open_box), 2);
  CHECK(c2.rattlers == 2);
  CHECK(c2.z_no_rattlers == doctest::Approx(2.0 * 17.0 / 8.0));  // C-B contact gone
  CHECK_THROWS_AS(find_rattlers(2, {}, -1), std::invalid_argument);
}

TEST_CASE("The contact search agrees with brute force and with the pair force loop") {
  using law_t = granular_law<hertz_normal, no_damping, frictionless>;
  const lees_edwards_box box(8.0, 0.1, 0.43);  // large enough for the cell-list path
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 1.0), species::sphere("b", 0.36, 1.0)};
  std::vector<int> types(300);
  for (std::size_t i = 0; i < types.size(); ++i) types[i] = static_cast<int>(i % 2);
  s.resize(types);
  const counter_rng rng(9);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), rng_stream::packing);
    s.x.col(i) = 8.0 * vec3(u.u[0], u.u[1], u.u[2]);
  }
  std::vector<int> brute(s.size(), 0);
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (Eigen::Index j = i + 1; j < s.n(); ++j)
      if (box.minimum_image(vec3(s.x.col(i) - s.x.col(j))).norm() < s.radius[i] + s.radius[j]) {
        ++brute[static_cast<std::size_t>(i)];
        ++brute[static_cast<std::size_t>(j)];
      }
  const auto z = coordination_numbers(s, box);
  CHECK(z == brute);
  pair_force_field<law_t> field(law_t{hertz_normal::from_material(1.0, 0.2), {}, {}}, 0.1);
  const auto totals = field.accumulate(s, box, 0.01, 0);
  CHECK(field.contact_numbers() == z);

  // The observable takes z from the contact numbers when given, with the same answer.
  coordination obs;
  obs.sample({s, box, &totals, 0, 0.0});
  obs.sample({s, box, &totals, 1, 0.1, &field.contact_numbers()});
  const auto r = obs.result().at(0);
  REQUIRE(r.samples() == 2);
  CHECK(r.values(0, 0) == doctest::Approx(2.0 * static_cast<double>(totals.contacts) / 300.0));
  CHECK(r.values(1, 0) == doctest::Approx(r.values(0, 0)));
  CHECK(r.values(1, 1) == r.values(0, 1));
  const std::vector<int> wrong(3, 0);
  CHECK_THROWS_AS(obs.sample({s, box, &totals, 2, 0.2, &wrong}), std::invalid_argument);

  // From the force field's Verlet list (skin 0.1): the same pairs in the same order, and the same
  // row, with no list built.
  const auto own = contact_pairs(s, box);
  const auto from_list = contact_pairs(s, box, field.list());
  REQUIRE(from_list.size() == own.size());
  REQUIRE(field.list().pair_count() > own.size());  // the list holds non-touching candidates too
  for (std::size_t k = 0; k < own.size(); ++k) {
    CHECK(from_list[k].i == own[k].i);
    CHECK(from_list[k].j == own[k].j);
  }
  observation o{s, box, &totals, 3, 0.3, &field.contact_numbers()};
  o.contact_list = &field.list();
  obs.sample(o);
  const auto r3 = obs.result().at(0);
  CHECK(r3.values(2, 1) == r3.values(1, 1));
  CHECK(r3.values(2, 2) == r3.values(1, 2));
  neighbor_list other(0.1);
  CHECK_THROWS_AS(contact_pairs(s, box, other), std::invalid_argument);
}
