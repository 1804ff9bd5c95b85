// Where a start's E_blocked(T*) curve reaches the energy of the shear's inherent structures
// (compare_inherent): the crossing itself, and an error that holds both the curve's band and the
// inherent structures' own error (a mean over a few frames, often the larger of the two).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "detail.hpp"

using namespace edwards;

namespace {

population_summary summary_with_curve(estimate inherent_energy) {
  population_summary s;
  s.t_dyn = {1e-4, 1e-5};
  population_start_result r;
  r.start = "random";
  for (int k = 0; k < 5; ++k) {  // E = 1e-3 (1 + k) at T* = 1e-4 2^k, errors 1e-5
    population_point pt;
    pt.name = "curve" + std::to_string(k + 1);
    pt.t_star = 1e-4 * std::pow(2.0, k);
    pt.energy.mean = {1e-3 * (1.0 + k), 1e-5};
    r.points.push_back(pt);
    r.curve.push_back(static_cast<std::size_t>(k));
  }
  s.starts.push_back(r);
  population_point is;
  is.name = "shear_inherent";
  is.energy.mean = inherent_energy;
  s.shear_inherent = is;
  population_detail::compare_inherent(s);
  return s;
}

}  // namespace

TEST_CASE("T* at the shear's inherent-structure energy: its error includes that energy's error") {
  const auto exact = summary_with_curve({2.5e-3, 0.0}).starts[0];
  REQUIRE(exact.inherent_crossing.found);
  CHECK(exact.t_inherent.value > 2e-4);
  CHECK(exact.t_inherent.value < 4e-4);
  const double band = exact.t_inherent.error;
  CHECK(band > 0.0);
  CHECK(band < 1e-5);  // the curve's errors (1 % of a level spacing) alone

  // The inherent structures' energy +- 5e-4 crosses at 2e-4 and 4e-4: half their distance, 1e-4,
  // added in quadrature to the band.
  const auto noisy = summary_with_curve({2.5e-3, 5e-4}).starts[0];
  REQUIRE(noisy.inherent_crossing.found);
  CHECK(noisy.t_inherent.value == exact.t_inherent.value);
  CHECK(noisy.t_inherent.error == doctest::Approx(std::hypot(band, 1e-4)).epsilon(1e-6));

  // An error that takes the target off the curve leaves the crossing's error undefined.
  const auto lost = summary_with_curve({2.5e-3, 2e-3}).starts[0];
  CHECK(lost.inherent_crossing.found);
  CHECK(std::isnan(lost.t_inherent.error));
}
