// spatial_order / reorder: a permutation sorted by z slab, y, x cell; every per-grain array moves
// with its grain (ids included), and the physics does not see the order: the forces per id are
// the same before and after.
#include <doctest/doctest.h>

#include <map>
#include <stdexcept>

#include "edwards/core/rng.hpp"
#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/geometry/spatial_order.hpp"

using namespace edwards;

namespace {

particle_state random_state(int n, double length) {
  particle_state s;
  s.species_table = paper_species();
  std::vector<int> types(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) types[static_cast<std::size_t>(i)] = (i * 7) % 2;
  s.resize(types);
  const counter_rng rng(17);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), rng_stream::packing);
    const auto g = rng.normal4(1, static_cast<std::uint64_t>(i), rng_stream::velocities);
    for (int k = 0; k < 3; ++k) {
      s.x(k, i) = u.u[k] * length;
      s.v(k, i) = 0.01 * g.z[k];
      s.w(k, i) = 0.02 * g.z[(k + 1) % 4];
      s.image(k, i) = static_cast<int>(i % 5) - 2 + k;
    }
    s.id[static_cast<std::size_t>(i)] = 1000 + 3 * i;
  }
  return s;
}

}  // namespace

TEST_CASE("spatial_order sorts by z slab, then y, then x cell, and reorder moves every field") {
  const double length = 9.0;
  const lees_edwards_box box(length);
  const auto s0 = random_state(300, length);
  const auto order = spatial_order(s0.x, box, 2.2);
  REQUIRE(order.size() == s0.size());
  auto s = s0;
  reorder(s, order);
  const int cells = 4;  // floor(9 / 2.2)
  auto key = [&](const particle_state& st, Eigen::Index i) {
    auto c = [&](int k) { return std::min(cells - 1, static_cast<int>(st.x(k, i) / length * cells)); };
    return (c(2) * cells + c(1)) * cells + c(0);
  };
  for (Eigen::Index k = 1; k < s.n(); ++k) CHECK(key(s, k - 1) <= key(s, k));
  std::map<std::int64_t, Eigen::Index> where;
  for (Eigen::Index i = 0; i < s0.n(); ++i) where[s0.id[static_cast<std::size_t>(i)]] = i;
  for (Eigen::Index k = 0; k < s.n(); ++k) {
    const auto i = where.at(s.id[static_cast<std::size_t>(k)]);
    CHECK(i == order[static_cast<std::size_t>(k)]);
    CHECK(s.type[static_cast<std::size_t>(k)] == s0.type[static_cast<std::size_t>(i)]);
    CHECK(s.x.col(k) == s0.x.col(i));
    CHECK(s.v.col(k) == s0.v.col(i));
    CHECK(s.w.col(k) == s0.w.col(i));
    CHECK(s.image.col(k) == s0.image.col(i));
    CHECK(s.radius[k] == s0.radius[i]);
    CHECK(s.mass[k] == s0.mass[i]);
    CHECK(s.inertia[k] == s0.inertia[i]);
  }
  CHECK_THROWS_AS(reorder(s, std::vector<Eigen::Index>(s.size(), 0)), std::invalid_argument);
  CHECK_THROWS_AS(spatial_order(s.x, box, 0.0), std::invalid_argument);
}

TEST_CASE("contact forces and torques per grain id do not depend on the order of the grains") {
  const double length = 7.5;
  const lees_edwards_box box(length, 1e-3, 0.31);
  auto a = random_state(200, length);  // 0.54 of the volume: many overlaps
  auto b = a;
  reorder(b, spatial_order(b.x, box, 2.2));
  using law_t = granular_law<hertz_normal, viscoelastic_damping, mindlin_coulomb>;
  const law_t law{hertz_normal::from_material(1.0, 0.2), {}, mindlin_coulomb::from_material(1.0, 0.2, 0.3)};
  pair_force_field<law_t> fa(law, 0.2), fb(law, 0.2);
  for (auto* s : {&a, &b}) {
    s->f.setZero();
    s->torque.setZero();
  }
  const auto ta = fa.accumulate(a, box, 0.02, 0);
  const auto tb = fb.accumulate(b, box, 0.02, 0);
  REQUIRE(ta.contacts > 100);
  CHECK(ta.contacts == tb.contacts);
  // Only the summation order differs: relative rounding of the force scale.
  const double fscale = a.f.cwiseAbs().maxCoeff();
  const double tscale = a.torque.cwiseAbs().maxCoeff();
  REQUIRE(tscale > 0.0);
  std::map<std::int64_t, Eigen::Index> where;
  for (Eigen::Index i = 0; i < b.n(); ++i) where[b.id[static_cast<std::size_t>(i)]] = i;
  double df = 0.0, dt = 0.0;
  for (Eigen::Index i = 0; i < a.n(); ++i) {
    const auto k = where.at(a.id[static_cast<std::size_t>(i)]);
    df = std::max(df, (a.f.col(i) - b.f.col(k)).norm() / fscale);
    dt = std::max(dt, (a.torque.col(i) - b.torque.col(k)).norm() / tscale);
  }
  CHECK(df < 1e-13);
  CHECK(dt < 1e-12);
  CHECK(ta.energy == doctest::Approx(tb.energy).epsilon(1e-13));
}
