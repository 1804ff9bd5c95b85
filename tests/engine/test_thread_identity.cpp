// The contact loop on 1, 2 and 3 threads gives the same trajectory bit for bit: its blocks and
// their reduction order depend on the grain count alone (pair_block_count), never on the threads.
#include <doctest/doctest.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "small_packing.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

// The 64-grain packing tiled c^3 times (a periodic packing tiles space), with random velocities
// and spins so that the tiles differ and every part of the law works.
particle_state tiled(const packing& pk, int c, lees_edwards_box& box) {
  const auto n = pk.state.n();
  std::vector<int> types;
  for (int k = 0; k < c * c * c; ++k) types.insert(types.end(), pk.state.type.begin(), pk.state.type.end());
  particle_state s;
  s.species_table = pk.state.species_table;
  s.resize(types);
  const double l = pk.box.length();
  Eigen::Index at = 0;
  for (int a = 0; a < c; ++a)
    for (int b = 0; b < c; ++b)
      for (int e = 0; e < c; ++e)
        for (Eigen::Index i = 0; i < n; ++i) s.x.col(at++) = pk.state.x.col(i) + l * vec3(a, b, e);
  box = lees_edwards_box(c * l, 1e-3, 0.0);
  const counter_rng rng(11);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto v = rng.normal4(0, static_cast<std::uint64_t>(i), 0);
    const auto w = rng.normal4(1, static_cast<std::uint64_t>(i), 0);
    s.v.col(i) = 1e-3 * vec3(v.z[0], v.z[1], v.z[2]);
    s.v(1, i) += box.streaming_velocity(s.x(2, i));
    s.w.col(i) = 1e-3 * vec3(w.z[0], w.z[1], w.z[2]);
  }
  return s;
}

}  // namespace

TEST_CASE("1, 2 and 3 threads give bit-identical sheared trajectories, list rebuilds included") {
  lees_edwards_box box;
  const particle_state start = tiled(testing::small_packing(), 5, box);  // 8,000 grains
  REQUIRE(pair_block_count(start.n()) == 3);
  contact_parameters p;
  p.friction = 0.3;
  p.damping = "viscoelastic";
  with_contact_law(p, [&](auto law) {
    using field_t = pair_force_field<decltype(law)>;
    auto run = [&](unsigned threads) {
      field_t field(law, 0.1 * start.max_radius());
      field.set_threads(threads);
      dem_dynamics<field_t> md(start, box, std::move(field), 0.02);
      for (int k = 0; k < 150; ++k) md.step();
      return md;
    };
    const auto one = run(1);
    REQUIRE(one.field().list().build_count() > 1);  // the histories were carried across a rebuild
    REQUIRE(one.totals().contacts > 10000);
    for (const unsigned threads : {2u, 3u}) {
      CAPTURE(threads);
      const auto other = run(threads);
      CHECK(testing::same_bits(one.state().x, other.state().x));
      CHECK(testing::same_bits(one.state().v, other.state().v));
      CHECK(testing::same_bits(one.state().w, other.state().w));
      CHECK(testing::same_bits(one.state().f, other.state().f));
      CHECK(testing::same_bits(one.state().torque, other.state().torque));
      CHECK(testing::same_bits(one.totals().energy, other.totals().energy));
      CHECK(testing::same_bits(Eigen::MatrixXd(one.totals().virial), Eigen::MatrixXd(other.totals().virial)));
      CHECK(one.field().contact_numbers() == other.field().contact_numbers());
    }
  });
}

TEST_CASE("The blocks of the contact loop are set by the grain count alone") {
  CHECK(pair_block_count(0) == 1);
  CHECK(pair_block_count(4095) == 1);
  CHECK(pair_block_count(4096) == 2);
  CHECK(pair_block_count(8192) == 4);
  CHECK(pair_block_count(1000000) == 4);
}
