// The analysis parts of the anneal experiment: the shear reference (batch means, percentile,
// z-score, combined T_dyn), the T_Edw interpolation, and the refusal of bad options.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "edwards/core/rng.hpp"
#include "edwards/protocols/anneal.hpp"

using namespace edwards;

namespace {

std::vector<double> gaussian(std::uint64_t seed, std::size_t n, double mean, double sd) {
  const counter_rng rng(seed);
  std::vector<double> x;
  for (std::uint64_t i = 0; x.size() < n; ++i)
    for (double z : rng.normal4(0, i, 0).z)
      if (x.size() < n) x.push_back(mean + sd * z);
  return x;
}

}  // namespace

TEST_CASE("shear reference: closed forms for percentile and z-score, combined T_dyn") {
  const auto r = make_shear_reference({1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0},
                                      {{"large", {2.0, 1.0}}, {"small", {5.0, 2.0}}}, 2);
  CHECK(r.energy_mean.value == doctest::Approx(4.5));
  CHECK(r.energy_sd == doctest::Approx(std::sqrt(6.0)));  // sum (x - 4.5)^2 = 42, / 7
  CHECK(r.percentile(4.5) == doctest::Approx(50.0));
  CHECK(r.percentile(0.0) == 0.0);
  CHECK(r.percentile(9.0) == 100.0);
  CHECK(r.z_score(4.5 + std::sqrt(6.0)) == doctest::Approx(1.0));
  // Batch means of {1,2,3,4} and {5,6,7,8}: 2.5 and 6.5, standard error |6.5 - 2.5| / 2.
  CHECK(r.energy_mean.error == doctest::Approx(2.0));
  // Weights 1/1 and 1/4: T = (2 + 5/4) / (5/4) = 2.6; error (1 + 2/4) / (5/4) = 1.2.
  CHECK(r.t_dyn.value == doctest::Approx(2.6));
  CHECK(r.t_dyn.error == doctest::Approx(1.2));
}

TEST_CASE("shear reference: batch-means error of independent samples is sd / sqrt(n)") {
  // 4000 iid normals, 20 batches: the batch-means estimate of the error of the mean has a relative
  // spread of 1 / sqrt(2 (20 - 1)) = 0.16; 3 sigma of that is 0.5. tau_int of iid samples is 1
  // within its own noise (window ~ 5 samples, spread ~ 0.1).
  const auto x = gaussian(7, 4000, 1.0, 0.1);
  const auto r = make_shear_reference(x, {}, 20);
  const double expected = 0.1 / std::sqrt(4000.0);
  CHECK(r.energy_mean.error == doctest::Approx(expected).epsilon(0.5));
  CHECK(r.autocorrelation_samples < 1.5);
  CHECK(r.t_dyn.value == 0.0);  // no species: no T_dyn
  CHECK_THROWS_WITH_AS(make_shear_reference({1.0, 2.0, 3.0}, {}, 2), doctest::Contains("batches"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make_shear_reference(x, {}, 1), doctest::Contains("reference_batches"), std::invalid_argument);
  // Unusable T_dyn (no error bar, or a negative combination from a noisy run): absent, not an error.
  CHECK(make_shear_reference(x, {{"large", {1.0, 0.0}}}, 10).t_dyn.value == 0.0);
  CHECK(make_shear_reference(x, {{"large", {2e-6, 7e-5}}, {"small", {-4e-5, 9e-5}}}, 10).t_dyn.value == 0.0);
  CHECK(make_shear_reference(x, {{"large", {2e-6, 7e-5}}, {"small", {-4e-5, 9e-5}}}, 10).t_dyn_species.size() == 2);
}

TEST_CASE("T_Edw on an exact line E = a + b log10 T*: the crossing and its error from <E>") {
  const double a = 5.0, b = 0.5;
  std::vector<double> t, e;
  std::vector<std::string> names;
  for (double lt : {-6.0, -5.5, -5.0, -4.5, -4.0}) {
    t.push_back(std::pow(10.0, lt));
    e.push_back(a + b * lt);
    names.push_back(std::string(1, static_cast<char>('a' + names.size())));
  }
  const estimate mean{a + b * (-4.8), 0.05};
  const auto r = find_edwards_temperature(t, e, names, mean, {std::pow(10.0, -4.8), 0.0});
  REQUIRE(r.found);
  CHECK(std::log10(r.t_edw.value) == doctest::Approx(-4.8).epsilon(1e-12));
  CHECK(r.ratio.value == doctest::Approx(1.0));
  CHECK(r.error_from_mean == doctest::Approx(0.05 / b));      // sigma(<E>) / slope, in log10 T*
  CHECK(r.error_from_fit == doctest::Approx(0.0).epsilon(1e-9));  // exact line: no scatter
  CHECK(r.t_edw.error == doctest::Approx(r.t_edw.value * std::log(10.0) * 0.1));
  CHECK(r.used.size() == 4);  // the bracketing pair and one neighbour on each side
  // Order of the input does not matter.
  std::vector<double> tr(t.rbegin(), t.rend()), er(e.rbegin(), e.rend());
  std::vector<std::string> nr(names.rbegin(), names.rend());
  CHECK(find_edwards_temperature(tr, er, nr, mean, {1.0, 0.0}).t_edw.value == doctest::Approx(r.t_edw.value));
}

TEST_CASE("T_Edw: outside the scanned range it is flagged, with E flat it is refused") {
  const std::vector<double> t{1e-6, 1e-5, 1e-4};
  const std::vector<std::string> n{"a", "b", "c"};
  const auto outside = find_edwards_temperature(t, {1.0, 2.0, 3.0}, n, {5.0, 0.1}, {1e-5, 0.0});
  CHECK_FALSE(outside.found);
  CHECK(outside.note.find("extrapolated") != std::string::npos);
  CHECK(outside.t_edw.value == doctest::Approx(1e-2));  // the line E = 7 + log10 T* continued to E = 5
  // Far beyond the scanned decades (here 47 decades) a line says nothing: no value.
  const auto far = find_edwards_temperature(t, {1.0, 2.0, 3.0}, n, {50.0, 0.1}, {1e-5, 0.0});
  CHECK_FALSE(far.found);
  CHECK(far.t_edw.value == 0.0);
  CHECK(far.note.find("not determined") != std::string::npos);
  const auto flat = find_edwards_temperature(t, {2.0, 2.0, 2.0}, n, {2.5, 0.1}, {1e-5, 0.0});
  CHECK_FALSE(flat.found);
  CHECK(flat.note.find("does not increase") != std::string::npos);
  CHECK_THROWS_AS((void)find_edwards_temperature(t, {1.0}, n, {1.0, 0.1}, {}), std::invalid_argument);
}

TEST_CASE("anneal parameters: bad values are refused, naming the field and the accepted range") {
  CHECK_NOTHROW(anneal_parameters{}.validate());
  const auto refused = [](auto edit, const char* field) {
    anneal_parameters p;
    edit(p);
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains(field), std::invalid_argument);
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("accepted"), std::invalid_argument);
  };
  refused([](anneal_parameters& p) { p.t_star_a = 0.0; }, "t_star_a");
  refused([](anneal_parameters& p) { p.t_aux_b = -1.0; }, "t_aux_b");
  refused([](anneal_parameters& p) { p.t_aux_final = 1e-9; }, "t_aux_final");  // above t_aux_b
  refused([](anneal_parameters& p) { p.t_dyn = -1.0; }, "t_dyn");
  refused([](anneal_parameters& p) { p.path2_factor = 0.0; }, "path2_factor");
  refused([](anneal_parameters& p) { p.path_order = "sideways"; }, "path_order");
  refused([](anneal_parameters& p) { p.t_star_fraction = 1.0; }, "t_star_fraction");
  refused([](anneal_parameters& p) { p.equilibrate_steps = 0; }, "equilibrate_steps");
  refused([](anneal_parameters& p) { p.path_steps = 1; }, "path_steps");
  refused([](anneal_parameters& p) { p.dt = std::nan(""); }, "dt");
  refused([](anneal_parameters& p) { p.gamma = -0.1; }, "gamma");
  refused([](anneal_parameters& p) { p.poisson_ratio = 0.5; }, "poisson_ratio");
  refused([](anneal_parameters& p) { p.blocked_tolerance = 0.0; }, "blocked_tolerance");
  refused([](anneal_parameters& p) { p.scan_points = 1; }, "scan_points");
  refused([](anneal_parameters& p) { p.scan_factor = 1.0; }, "scan_factor");
  refused([](anneal_parameters& p) { p.reference_skip = 1.0; }, "reference_skip");
  refused([](anneal_parameters& p) { p.output = ""; }, "output");
  anneal_parameters off;
  off.scan = false;
  off.scan_points = 0;  // ignored when the scan is off
  CHECK_NOTHROW(off.validate());
}
