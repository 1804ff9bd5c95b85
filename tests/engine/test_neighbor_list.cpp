// The Verlet list must never miss a contact, under any Lees-Edwards offset: compared with all pairs
// at every step of a fast sheared run that sweeps the offset through more than a full period.
#include <doctest/doctest.h>

#include "edwards/contact/contact_time.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "small_packing.hpp"

#include <vector>

using namespace edwards;

namespace {

// Pairs in contact that the list does not hold.
int missed_contacts(const particle_state& s, const lees_edwards_box& box, const neighbor_list& list) {
  int missed = 0;
  const auto& start = list.row_start();
  const auto& nbr = list.neighbors();
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (Eigen::Index j = i + 1; j < s.n(); ++j) {
      const double d = box.minimum_image(vec3(s.x.col(i) - s.x.col(j))).norm();
      if (d >= s.radius[i] + s.radius[j]) continue;
      const auto b = nbr.begin() + start[static_cast<std::size_t>(i)];
      const auto e = nbr.begin() + start[static_cast<std::size_t>(i) + 1];
      if (std::find(b, e, static_cast<std::int32_t>(j)) == e) ++missed;
    }
  return missed;
}

// The list's rows against all pairs: row i must be exactly the j > i within R_i + R_j + skin of i at
// the last build's positions, in increasing order (the cell search finds no pair twice or
// beyond the cutoff, and misses none).
void check_rows_exact(const neighbor_list& list, const Eigen::ArrayXd& radius, const lees_edwards_box& box) {
  const auto& x = list.positions_at_build();
  const lees_edwards_box at_build(box.length(), 0.0, list.strain_at_build());
  const auto& start = list.row_start();
  const auto& nbr = list.neighbors();
  int wrong_rows = 0;
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    std::vector<std::int32_t> want;
    for (Eigen::Index j = i + 1; j < x.cols(); ++j) {
      const double cut = radius[i] + radius[j] + list.skin();
      if (at_build.minimum_image(vec3(x.col(i) - x.col(j))).squaredNorm() < cut * cut)
        want.push_back(static_cast<std::int32_t>(j));
    }
    const std::vector<std::int32_t> have(nbr.begin() + start[static_cast<std::size_t>(i)],
                                         nbr.begin() + start[static_cast<std::size_t>(i) + 1]);
    if (have != want) ++wrong_rows;
  }
  CHECK(wrong_rows == 0);
}

}  // namespace

TEST_CASE("Neighbour list holds every contact during a sheared run, for cells and for all pairs") {
  // 24 grains: 2 cells per side (all pairs); 64: 3, the fewest the half stencil allows; 300: 5.
  for (const int grains : {24, 64, 300}) {
    CAPTURE(grains);
    packing_parameters pp;
    pp.grains = grains;
    pp.seed = 5;
    const auto pk = prepare_packing(pp);
    contact_parameters p;
    p.friction = 0.3;
    const auto tc = hertz_contact_time(pk.state.species_table, p, pk.report.pressure);
    const double dt = default_dt_fraction * tc.contact_time;
    // A shear rate high enough that the offset sweeps more than L in 4000 steps.
    const double rate = 1.5 / (4000 * dt);
    with_contact_law(p, [&](auto law) {
      dem_dynamics<pair_force_field<decltype(law)>> md(pk.state, lees_edwards_box(pk.box.length(), rate), 
                                                       pair_force_field<decltype(law)>(law, 0.1), dt);
      md.impose_streaming_profile();
      const int cells = static_cast<int>(std::floor(md.box().length() / (2.0 * pk.state.radius.maxCoeff() + 0.1)));
      CHECK(cells == (grains == 24 ? 2 : grains == 64 ? 3 : 5));
      int missed = 0;
      for (int k = 0; k < 4000; ++k) {
        md.step();
        // Every step for the small system; every third for the large one (all pairs is O(N^2)).
        if (grains < 100 || k % 3 == 0) missed += missed_contacts(md.state(), md.box(), md.field().list());
        if (k % 500 == 0) check_rows_exact(md.field().list(), md.state().radius, md.box());
      }
      CHECK(md.box().strain() * md.box().length() > md.box().length());
      CHECK(missed == 0);
      CHECK(md.field().list().build_count() > 3);
      return 0;
    });
  }
}
