// The binned velocity profile and its linear fit: an exact linear profile returns the shear
// rate; a known set of points returns the closed-form fit.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/observables/velocity_profile.hpp"

using namespace edwards;

TEST_CASE("An exactly linear profile recovers the shear rate, with zero deviation") {
  const double length = 8.0, rate = 3e-2;
  const lees_edwards_box box(length, rate, 0.2);
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 1.0)};
  // Two grains per bin, symmetric about the bin centre, with bin 3 of 8 left empty.
  std::vector<int> types(14, 0);
  s.resize(types);
  Eigen::Index g = 0;
  for (int k = 0; k < 8; ++k) {
    if (k == 3) continue;
    for (const double dz : {-0.3, 0.3}) {
      const double z = (k + 0.5) + dz;
      s.x.col(g) = vec3(0.1 * static_cast<double>(g), 0.5, z);
      s.v.col(g) = vec3(0.0, box.streaming_velocity(z), 0.0);
      ++g;
    }
  }
  velocity_profile p(8);
  p.sample({s, box, nullptr, 0, 0.0});
  p.sample({s, box, nullptr, 10, 1.0});
  CHECK(std::isnan(p.mean()[3]));
  CHECK(p.counts()[0] == 4.0);
  const auto f = p.fit();
  CHECK(f.points == 7);
  CHECK(f.slope == doctest::Approx(rate).epsilon(1e-12));
  CHECK(f.intercept == doctest::Approx(-rate * length / 2.0).epsilon(1e-12));
  CHECK(f.rms_deviation < 1e-15);
  const auto r = p.result();
  REQUIRE(r.size() == 3);
  CHECK(r[0].values.cols() == 8);
  CHECK(r[1].values(0, 7) == doctest::Approx(7.5));
  CHECK(r[2].values(0, 0) == doctest::Approx(rate));
  CHECK(r[2].step.at(0) == 10);
  p.reset();
  CHECK(p.result()[0].samples() == 0);
  CHECK_THROWS_AS(velocity_profile(0), std::invalid_argument);
}

TEST_CASE("The fit of a kinked profile against its closed form") {
  // Points (0, 0), (1, 1), (2, 0): slope 0, intercept 1/3, residuals -1/3, 2/3, -1/3.
  const auto f = fit_linear_profile(Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(0, 1, 0));
  CHECK(std::abs(f.slope) < 1e-15);
  CHECK(f.intercept == doctest::Approx(1.0 / 3.0));
  CHECK(f.rms_deviation == doctest::Approx(std::sqrt(2.0) / 3.0));
  const auto one = fit_linear_profile(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, NAN));
  CHECK(std::isnan(one.slope));
  CHECK(one.points == 1);
}
