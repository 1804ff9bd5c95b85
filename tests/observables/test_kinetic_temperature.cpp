// Kinetic temperatures on hand-set velocities (exact), on a Maxwell distribution (statistical,
// tolerance stated), and on the streaming profile (zero).
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/core/rng.hpp"
#include "edwards/observables/kinetic_temperature.hpp"

using namespace edwards;

namespace {

particle_state mixture(int n_a, int n_b, double box_length) {
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0), species::sphere("b", 0.7, 1.0)};
  std::vector<int> types(static_cast<std::size_t>(n_a), 0);
  types.insert(types.end(), static_cast<std::size_t>(n_b), 1);
  s.resize(types);
  const counter_rng rng(11);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), rng_stream::packing);
    s.x.col(i) = box_length * vec3(u.u[0], u.u[1], u.u[2]);
  }
  return s;
}

}  // namespace

TEST_CASE("Hand-set velocities give the exact kinetic temperatures") {
  auto s = mixture(4, 2, 10.0);
  const lees_edwards_box box(10.0, 0.05);
  // Species a: v_x = 1, 2, 3, 6 (mean 3, mean square deviation 14/4); species b: -1, 1 (1).
  const double vx[] = {1.0, 2.0, 3.0, 6.0, -1.0, 1.0};
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    s.v(0, i) = vx[i];
    s.v(1, i) = box.streaming_velocity(s.x(2, i));  // exactly on the profile along y
    s.w.col(i) = vec3(0.0, 0.0, 0.0);
  }
  s.w.col(0) = vec3(1.0, 2.0, 2.0);  // |w|^2 = 9 on one grain out of four
  const auto t = measure_kinetic_temperatures(s, box);
  const double ma = s.species_table[0].mass, mb = s.species_table[1].mass;
  CHECK(t.x[0] == doctest::Approx(ma * 3.5).epsilon(1e-14));
  CHECK(t.x[1] == doctest::Approx(mb * 1.0).epsilon(1e-14));
  // Only x fluctuates once the profile is removed: the 3-D value is a third of T_x.
  CHECK(t.translational[0] == doctest::Approx(ma * 3.5 / 3.0).epsilon(1e-12));
  CHECK(t.translational[1] == doctest::Approx(mb / 3.0).epsilon(1e-12));
  CHECK(t.rotational[0] == doctest::Approx(s.species_table[0].inertia * 9.0 / 4.0 / 3.0).epsilon(1e-14));
  CHECK(t.rotational[1] == 0.0);
}

TEST_CASE("Grains exactly on the streaming profile have zero 3-D kinetic temperature") {
  auto s = mixture(30, 30, 8.0);
  const lees_edwards_box box(8.0, 0.3, 0.4);
  for (Eigen::Index i = 0; i < s.n(); ++i) s.v.col(i) = vec3(0.0, box.streaming_velocity(s.x(2, i)), 0.0);
  const auto t = measure_kinetic_temperatures(s, box);
  CHECK(t.translational.isZero(0.0));
  CHECK(t.x.isZero(0.0));
}

TEST_CASE("A Maxwell distribution at temperature T gives T within the sampling error") {
  // n grains per species; each estimate is a mean of n (or 3n) chi-square(1) variables scaled
  // by T, so its relative standard deviation is sqrt(2/n) = 1% (x) and sqrt(2/(3n)) = 0.58%
  // (3-D, rotation). Tolerance: 5 standard deviations.
  const int n = 20000;
  const double temperature = 2.5e-3, length = 40.0;
  auto s = mixture(n, n, length);
  const lees_edwards_box box(length, 0.01);
  const counter_rng rng(5);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto z = rng.normal4(0, static_cast<std::uint64_t>(i), rng_stream::velocities);
    const auto y = rng.normal4(1, static_cast<std::uint64_t>(i), rng_stream::velocities);
    const double sv = std::sqrt(temperature / s.mass[i]);
    const double sw = std::sqrt(temperature / s.inertia[i]);
    // A drift along x and the shear profile along y, which the estimators must remove.
    s.v.col(i) = vec3(0.3 + sv * z.z[0], box.streaming_velocity(s.x(2, i)) + sv * z.z[1], sv * z.z[2]);
    s.w.col(i) = sw * vec3(z.z[3], y.z[0], y.z[1]);
  }
  const auto t = measure_kinetic_temperatures(s, box);
  for (Eigen::Index k = 0; k < 2; ++k) {
    CHECK(t.x[k] == doctest::Approx(temperature).epsilon(5.0 * std::sqrt(2.0 / n)));
    CHECK(t.translational[k] == doctest::Approx(temperature).epsilon(5.0 * std::sqrt(2.0 / (3.0 * n))));
    CHECK(t.rotational[k] == doctest::Approx(temperature).epsilon(5.0 * std::sqrt(2.0 / (3.0 * n))));
  }
}

TEST_CASE("The observable records one row per sample and species") {
  auto s = mixture(3, 3, 10.0);
  const lees_edwards_box box(10.0);
  s.v.row(0).setLinSpaced(6, 0.0, 1.0);
  kinetic_temperature obs;
  obs.sample({s, box, nullptr, 0, 0.0});
  obs.sample({s, box, nullptr, 10, 0.5});
  const auto r = obs.result();
  REQUIRE(r.size() == 3);
  CHECK(r[0].name == "kinetic_temperature_x");
  CHECK(r[0].columns == std::vector<std::string>{"a", "b"});
  CHECK(r[0].samples() == 2);
  CHECK(r[0].values(1, 0) == doctest::Approx(measure_kinetic_temperatures(s, box).x[0]));
  obs.reset();
  CHECK(obs.result()[0].samples() == 0);
}
