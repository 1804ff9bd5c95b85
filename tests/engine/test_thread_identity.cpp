// The contact loop on 1, 2 and 3 threads gives the same trajectory bit for bit: its blocks and
// their reduction order depend on the grain count alone (pair_block_count), never on the threads.
#include <doctest/doctest.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "small_packing.hpp"
#include "test_support.hpp"

using namespace edwards;

TEST_CASE("1, 2 and 3 threads give bit-identical sheared trajectories, list rebuilds included") {
  lees_edwards_box box;
  const particle_state start = testing::tiled(testing::small_packing(), 5, box);  // 8,000 grains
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
