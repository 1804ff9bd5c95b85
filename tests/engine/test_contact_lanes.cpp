// The contact loop evaluates the law over blocks of touching pairs, branch-free and vectorised
// (forces/contact_block.hpp). These tests hold it to the loop it replaced: the same bits as the
// law evaluated one pair at a time with branches, in list order, and the same bits on two lanes
// (SSE2) and four (AVX2).
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/contact/granular_law.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "small_packing.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

using law_t = granular_law<hertz_normal, viscoelastic_damping, mindlin_coulomb>;
using field_t = pair_force_field<law_t>;

law_t decks_law() {
  return {hertz_normal::from_material(1.0, 0.2), viscoelastic_damping{0.5, 1.0},
          mindlin_coulomb::from_material(1.0, 0.2, 0.3)};
}

struct reference_result {
  coords f, torque;
  double energy = 0.0;
  double virial[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<int> z;
  std::vector<mindlin_coulomb::history> h;
  std::size_t contacts = 0, slides = 0;
};

// Mindlin with Coulomb written with branches, as one contact at a time would have it.
void branching_mindlin(const mindlin_coulomb& t, const double n[3], const double vt[3], double a, double fn,
                       double gamma_t, double dt, double xi[3], double ft[3], std::size_t& slides) {
  const double before = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
  if (before != 0.0) {
    const double dn = n[0] * xi[0] + n[1] * xi[1] + n[2] * xi[2];
    for (int k = 0; k < 3; ++k) xi[k] -= dn * n[k];
    const double after = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    if (after > 0.0) {
      const double q = std::sqrt(before / after);
      for (int k = 0; k < 3; ++k) xi[k] *= q;
    }
  }
  for (int k = 0; k < 3; ++k) xi[k] += vt[k] * dt;
  const double kt = t.k_t * a;
  for (int k = 0; k < 3; ++k) ft[k] = -kt * xi[k] - gamma_t * vt[k];
  const double cap = t.mu * std::abs(fn);
  const double ft2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
  if (ft2 > cap * cap) {
    ++slides;
    const double scale = ft2 > 0.0 ? cap / std::sqrt(ft2) : 0.0;
    const double inv_kt = kt > 0.0 ? 1.0 / kt : 0.0;
    for (int k = 0; k < 3; ++k) {
      ft[k] *= scale;
      xi[k] = -(ft[k] + gamma_t * vt[k]) * inv_kt;
    }
  }
}

// The listed pairs one at a time, in list order, each image by minimum_image, the law with
// branches; forces on i summed over its row and added at the row's end.
reference_result reference_loop(const law_t& law, const neighbor_list& list,
                                std::vector<mindlin_coulomb::history> h, const particle_state& s,
                                const lees_edwards_box& box, double dt) {
  const auto n = s.n();
  reference_result out;
  out.f = coords::Zero(3, n);
  out.torque = coords::Zero(3, n);
  out.z.assign(static_cast<std::size_t>(n), 0);
  const auto& start = list.row_start();
  const auto& nbr = list.neighbors();
  for (Eigen::Index i = 0; i < n; ++i) {
    double fi[3] = {0, 0, 0}, ti[3] = {0, 0, 0};
    const double ri = s.radius[i], mi = s.mass[i];
    for (auto k = start[static_cast<std::size_t>(i)]; k < start[static_cast<std::size_t>(i) + 1]; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const Eigen::Index j = nbr[ku];
      int nz = 0;
      const vec3 rv = box.minimum_image(vec3(s.x.col(i) - s.x.col(j)), nz);
      const double r[3] = {rv.x(), rv.y(), rv.z()};
      const double rj = s.radius[j], mj = s.mass[j];
      const double sum = ri + rj;
      const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
      if (d2 >= sum * sum) {
        h[ku] = {};
        continue;
      }
      const double d = std::sqrt(d2);
      const double inv_d = 1.0 / d;
      const double nv[3] = {r[0] * inv_d, r[1] * inv_d, r[2] * inv_d};
      const double delta = sum - d;
      const double r_eff = ri * rj / sum, m_eff = mi * mj / (mi + mj);
      const double ux = s.v(0, i) - s.v(0, j);
      const double uy = s.v(1, i) - s.v(1, j) - nz * box.velocity_jump();
      const double uz = s.v(2, i) - s.v(2, j);
      const double vn = ux * nv[0] + uy * nv[1] + uz * nv[2];
      double av[3];
      for (int e = 0; e < 3; ++e) av[e] = ri * s.w(e, i) + rj * s.w(e, j);
      const double vt[3] = {ux - vn * nv[0] - (av[1] * nv[2] - av[2] * nv[1]),
                            uy - vn * nv[1] - (av[2] * nv[0] - av[0] * nv[2]),
                            uz - vn * nv[2] - (av[0] * nv[1] - av[1] * nv[0])};
      const double a = std::sqrt(r_eff * delta);
      const double fn_elastic = law.normal.k_n * a * delta;
      const double gamma_n = law.damping.eta_n * a * m_eff;
      const double gamma_t = law.damping.tangential_ratio * gamma_n;
      const double fn = fn_elastic - gamma_n * vn;
      double xi[3] = {h[ku].xi[0], h[ku].xi[1], h[ku].xi[2]}, ft[3];
      branching_mindlin(law.tangential, nv, vt, a, fn, gamma_t, dt, xi, ft, out.slides);
      h[ku].xi = vec3(xi[0], xi[1], xi[2]);
      double force[3];
      for (int e = 0; e < 3; ++e) force[e] = fn * nv[e] + ft[e];
      const double c[3] = {nv[1] * ft[2] - nv[2] * ft[1], nv[2] * ft[0] - nv[0] * ft[2],
                           nv[0] * ft[1] - nv[1] * ft[0]};
      for (int e = 0; e < 3; ++e) {
        fi[e] += force[e];
        out.f(e, j) -= force[e];
        ti[e] -= ri * c[e];
        out.torque(e, j) -= rj * c[e];
      }
      out.energy += 0.4 * fn_elastic * delta;
      for (int e = 0; e < 3; ++e)
        for (int g = 0; g < 3; ++g) out.virial[3 * e + g] += r[e] * force[g];
      ++out.contacts;
      ++out.z[static_cast<std::size_t>(i)];
      ++out.z[static_cast<std::size_t>(j)];
    }
    for (int e = 0; e < 3; ++e) {
      out.f(e, i) += fi[e];
      out.torque(e, i) += ti[e];
    }
  }
  out.h = std::move(h);
  return out;
}

}  // namespace

TEST_CASE("The block loop gives the bits of the branching law, one pair at a time in list order") {
  lees_edwards_box box;
  const particle_state start = testing::tiled(testing::small_packing(), 3, box);  // 1,728 grains: one block
  REQUIRE(pair_block_count(start.n()) == 1);
  const double dt = 0.02;
  dem_dynamics<field_t> md(start, box, field_t(decks_law(), 0.1 * start.max_radius()), dt);
  for (int k = 0; k < 60; ++k) md.step();  // springs loaded, some of them sliding
  std::size_t loaded = 0;
  for (const auto& h : md.field().histories()) loaded += h.xi.squaredNorm() > 0.0 ? 1 : 0;
  REQUIRE(loaded > 3000);

  for (const bool wide : {false, true}) {
    CAPTURE(wide);
    field_t field = md.field();
    field.set_wide_lanes(wide);
    particle_state s = md.state();
    s.f.setZero();
    s.torque.setZero();
    const auto before = field.histories();
    const auto builds = field.list().build_count();
    const force_totals totals = field.accumulate(s, md.box(), dt, md.step_count());
    REQUIRE(field.list().build_count() == builds);  // the same list for both
    const reference_result ref = reference_loop(field.law(), field.list(), before, s, md.box(), dt);
    REQUIRE(ref.contacts > 3000);
    REQUIRE(ref.slides > ref.contacts / 100);  // the Coulomb cap is exercised
    CHECK(totals.contacts == ref.contacts);
    CHECK(testing::same_bits(s.f, ref.f));
    CHECK(testing::same_bits(s.torque, ref.torque));
    CHECK(testing::same_bits(totals.energy, ref.energy));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) CHECK(testing::same_bits(totals.virial(a, b), ref.virial[3 * a + b]));
    CHECK(field.contact_numbers() == ref.z);
    REQUIRE(field.histories().size() == ref.h.size());
    std::size_t differing = 0;
    for (std::size_t k = 0; k < ref.h.size(); ++k)
      differing += testing::same_bits(Eigen::MatrixXd(field.histories()[k].xi), Eigen::MatrixXd(ref.h[k].xi)) ? 0 : 1;
    CHECK(differing == 0);
  }
}

TEST_CASE("Two lanes (SSE2) and four (AVX2) give bit-identical sheared trajectories") {
  if (!avx2_available()) {
    MESSAGE("no AVX2 on this processor: only the two-lane loop exists here");
    return;
  }
  lees_edwards_box box;
  const particle_state start = testing::tiled(testing::small_packing(), 5, box);  // 8,000 grains, 3 blocks
  auto run = [&](bool wide) {
    field_t field(decks_law(), 0.1 * start.max_radius());
    field.set_wide_lanes(wide);
    REQUIRE(field.wide_lanes() == wide);
    dem_dynamics<field_t> md(start, box, std::move(field), 0.02);
    for (int k = 0; k < 100; ++k) md.step();
    return md;
  };
  const auto two = run(false);
  const auto four = run(true);
  REQUIRE(two.totals().contacts > 10000);
  CHECK(testing::same_bits(two.state().x, four.state().x));
  CHECK(testing::same_bits(two.state().v, four.state().v));
  CHECK(testing::same_bits(two.state().w, four.state().w));
  CHECK(testing::same_bits(two.state().f, four.state().f));
  CHECK(testing::same_bits(two.state().torque, four.state().torque));
  CHECK(testing::same_bits(two.totals().energy, four.totals().energy));
}
