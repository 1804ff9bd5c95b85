// The pair loop reuses the periodic image of each listed pair found at the list build (no
// rounding per pair). Contract: its forces are those of a brute-force sum over all pairs with
// lees_edwards_box::minimum_image, whatever the grains and the offset do between builds:
// grains wrapped across every face, the offset wrapping around L several times, box rescaling.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "edwards/core/rng.hpp"
#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"

using namespace edwards;

namespace {

constexpr double k_n = 4.0 / (3.0 * 0.8);
constexpr double gamma_n = 0.05;

using law_t = granular_law<hertz_normal, constant_damping, frictionless>;

// Hertz plus constant normal damping (so the velocity jump across z faces enters), summed over
// all pairs; scale[i] = sum of the contact force magnitudes on i (the scale of rounding).
void brute_force(const particle_state& s, const lees_edwards_box& box, coords& f, std::vector<double>& scale) {
  f = coords::Zero(3, s.n());
  scale.assign(s.size(), 0.0);
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (Eigen::Index j = i + 1; j < s.n(); ++j) {
      int nz = 0;
      const vec3 r = box.minimum_image(vec3(s.x.col(i) - s.x.col(j)), nz);
      const double d = r.norm();
      const double delta = s.radius[i] + s.radius[j] - d;
      if (delta <= 0.0) continue;
      const vec3 n = r / d;
      const double r_eff = s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]);
      vec3 u = s.v.col(i) - s.v.col(j);
      u.y() -= nz * box.velocity_jump();
      const vec3 fc = (k_n * std::sqrt(r_eff * delta) * delta - gamma_n * u.dot(n)) * n;
      f.col(i) += fc;
      f.col(j) -= fc;
      scale[static_cast<std::size_t>(i)] += fc.norm();
      scale[static_cast<std::size_t>(j)] += fc.norm();
    }
}

// A random dense configuration of the paper's mixture (overlaps allowed: only forces are compared).
particle_state random_grains(int n, double length, std::uint64_t seed) {
  particle_state s;
  s.species_table = paper_species();
  std::vector<int> types(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) types[static_cast<std::size_t>(i)] = i % 2;
  s.resize(types);
  const counter_rng rng(seed);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), rng_stream::packing);
    for (int k = 0; k < 3; ++k) s.x(k, i) = u.u[k] * length;
    const auto w = rng.normal4(1, static_cast<std::uint64_t>(i), rng_stream::velocities);
    for (int k = 0; k < 3; ++k) s.v(k, i) = 0.01 * w.z[k];
  }
  return s;
}

double worst_error(const particle_state& s, const coords& ref, const std::vector<double>& scale) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const double diff = (s.f.col(i) - ref.col(i)).norm();
    const double sc = scale[static_cast<std::size_t>(i)];
    worst = std::max(worst, sc > 0.0 ? diff / sc : diff);
  }
  return worst;
}

}  // namespace

TEST_CASE("stored pair images give the minimum-image forces while grains wrap and the offset wraps") {
  // 60 grains in a box of 6.8 (volume fraction 0.55): three cells of 2.2 per side, and
  // L > 2 (reach + skin) = 4.8, so the images are stored.
  auto s = random_grains(60, 6.8, 11);
  lees_edwards_box box(6.8, 0.0, 0.0);
  pair_force_field<law_t> field(law_t{hertz_normal::from_material(1.0, 0.2), constant_damping{gamma_n, 0.0}, {}}, 0.2);
  const counter_rng rng(5);
  double worst = 0.0;
  coords ref;
  std::vector<double> scale;
  std::uint64_t wraps = 0;
  for (std::uint64_t step = 0; step < 8000; ++step) {
    // Small random moves (wrapped, so grains cross every face) and a strain of 5e-4 per step:
    // the offset wraps around L 4 times; the list rebuilds when moves and offset use up the skin
    // (every 20 steps or so), so wrapped grains live with stored images in between.
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const auto u = rng.uniform4(step + 2, static_cast<std::uint64_t>(i), rng_stream::packing);
      for (int k = 0; k < 3; ++k) s.x(k, i) += 0.002 * (2.0 * u.u[k] - 1.0);
      const vec3 before = s.x.col(i);
      box.wrap(s.x.col(i), s.v.col(i), s.image.col(i));
      if ((vec3(s.x.col(i)) - before).norm() > 1.0) ++wraps;
    }
    box.set_shear_rate(5e-4 / 0.02);
    box.advance(0.02);
    if (step == 4000) {  // a rescaling of the box, as during packing preparation
      box.set_length(box.length() * 1.001);
      s.x *= 1.001;
    }
    s.f.setZero();
    s.torque.setZero();
    field.accumulate(s, box, 0.02, step);
    brute_force(s, box, ref, scale);
    worst = std::max(worst, worst_error(s, ref, scale));
  }
  MESSAGE("worst |dF| / sum |F_c| = " << worst << ", grains wrapped " << wraps << " times, "
                                      << field.list().build_count() << " list builds");
  CHECK(wraps > 50);
  CHECK(field.list().build_count() > 5);
  CHECK(field.list().images_fixed());
  CHECK(box.strain() > 4.0);
  // Summation order differs from the brute force: rounding only.
  CHECK(worst < 1e-12);
}

TEST_CASE("a box too small for fixed images falls back to the minimum image per pair") {
  // L = 4.2 < 2 (reach + skin) = 4.8: images are not stored, forces still exact.
  auto s = random_grains(12, 4.2, 3);
  const lees_edwards_box box(4.2, 0.0, 0.37);
  pair_force_field<law_t> field(law_t{hertz_normal::from_material(1.0, 0.2), constant_damping{gamma_n, 0.0}, {}}, 0.2);
  s.f.setZero();
  field.accumulate(s, box, 0.02, 0);
  CHECK_FALSE(field.list().images_fixed());
  coords ref;
  std::vector<double> scale;
  brute_force(s, box, ref, scale);
  CHECK(worst_error(s, ref, scale) < 1e-12);
}
