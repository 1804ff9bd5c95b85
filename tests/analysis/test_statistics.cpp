#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "edwards/analysis/statistics.hpp"

using namespace edwards;

namespace {

std::vector<double> normal_sample(std::uint64_t seed, int n) {
  const counter_rng rng(seed);
  std::vector<double> x;
  for (int i = 0; x.size() < static_cast<std::size_t>(n); ++i) {
    const auto z = rng.normal4(0, static_cast<std::uint64_t>(i), 0);
    for (double v : z.z)
      if (x.size() < static_cast<std::size_t>(n)) x.push_back(v);
  }
  return x;
}

double subset_mean(const std::vector<double>& x, const std::vector<int>& idx) {
  double s = 0.0;
  for (int i : idx) s += x[static_cast<std::size_t>(i)];
  return s / static_cast<double>(idx.size());
}

}  // namespace

TEST_CASE("mean, variance and standard error of a small sample (closed form)") {
  const std::vector<double> x{1.0, 2.0, 4.0, 5.0};
  CHECK(mean(x) == doctest::Approx(3.0));
  CHECK(variance(x) == doctest::Approx(10.0 / 3.0));  // (4 + 1 + 1 + 4) / 3
  CHECK(standard_error(x) == doctest::Approx(std::sqrt(10.0 / 12.0)));
  CHECK_THROWS_AS((void)mean(std::vector<double>{}), std::invalid_argument);
  CHECK_THROWS_AS((void)variance(std::vector<double>{1.0}), std::invalid_argument);
}

TEST_CASE("jackknife of the mean reproduces the standard error exactly") {
  // For a linear estimator the delete-one jackknife variance is exactly s^2 / n.
  const auto x = normal_sample(7, 37);
  const auto jk = jackknife(37, [&](const std::vector<int>& idx) { return subset_mean(x, idx); });
  CHECK(jk.value == doctest::Approx(mean(x)));
  CHECK(jk.error == doctest::Approx(standard_error(x)).epsilon(1e-12));
  CHECK(std::abs(jk.bias) < 1e-12);
  CHECK(jk.samples.size() == 37);
}

TEST_CASE("jackknife bias correction turns the 1/n variance into the unbiased one") {
  // Known identity: the jackknife-corrected plug-in variance equals the (n-1) estimator.
  const auto x = normal_sample(11, 20);
  const subset_estimator plug_in = [&](const std::vector<int>& idx) {
    const double m = subset_mean(x, idx);
    double s = 0.0;
    for (int i : idx) s += (x[static_cast<std::size_t>(i)] - m) * (x[static_cast<std::size_t>(i)] - m);
    return s / static_cast<double>(idx.size());
  };
  const auto jk = jackknife(20, plug_in);  // the std::function overload
  CHECK(jk.bias_corrected() == doctest::Approx(variance(x)).epsilon(1e-12));
  CHECK_THROWS_AS((void)jackknife(1, plug_in), std::invalid_argument);
}

TEST_CASE("bootstrap of the mean: error matches s sqrt((n-1)/n) / sqrt(n), reproducible from the seed") {
  const int n = 50;
  const auto x = normal_sample(3, n);
  auto f = [&](const std::vector<int>& idx) { return subset_mean(x, idx); };
  const int resamples = 4000;
  const auto b = bootstrap(n, f, resamples, counter_rng(42));
  // The ideal bootstrap error of a mean is the plug-in sd / sqrt(n). With B resamples the
  // estimated sd has relative error ~ 1/sqrt(2B) = 1.1 %; 5 % is more than 4 of those.
  const double ideal = std::sqrt(variance(x) * (n - 1.0) / n / n);
  CHECK(b.error == doctest::Approx(ideal).epsilon(0.05));
  // Bias of the mean is zero; its bootstrap estimate is noise of size ideal / sqrt(B).
  CHECK(std::abs(b.bias) < 5.0 * ideal / std::sqrt(double(resamples)));
  const auto again = bootstrap(n, f, resamples, counter_rng(42));
  CHECK(again.samples == b.samples);
  const auto other = bootstrap(n, f, resamples, counter_rng(43));
  CHECK(other.samples != b.samples);
}

TEST_CASE("unweighted line fit: hand-computed example") {
  const std::vector<double> x{0, 1, 2, 3}, y{1, 3, 2, 5};
  const auto f = fit_line(x, y);
  // xm = 1.5, Sxx = 5, Sxy = 5.5, RSS = 2.7, s^2 = 1.35.
  CHECK(f.slope == doctest::Approx(1.1));
  CHECK(f.intercept == doctest::Approx(1.1));
  CHECK(f.chi2 == doctest::Approx(2.7));
  CHECK(f.dof == 2);
  CHECK(f.slope_error == doctest::Approx(std::sqrt(1.35 / 5.0)));
  CHECK(f.intercept_error == doctest::Approx(std::sqrt(1.35 * (0.25 + 2.25 / 5.0))));
  CHECK(f.covariance == doctest::Approx(-1.35 * 1.5 / 5.0));
}

TEST_CASE("line fit edge cases and bad input") {
  const std::vector<double> x2{1, 2}, y2{3, 5};
  const auto f = fit_line(x2, y2);
  CHECK(f.slope == doctest::Approx(2.0));
  CHECK(std::isnan(f.slope_error));  // exact two-point line: no residual to estimate errors from
  CHECK_THROWS_AS((void)fit_line(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3}),
                  std::invalid_argument);
  CHECK_THROWS_AS((void)fit_line(std::vector<double>{1, 2}, std::vector<double>{1}), std::invalid_argument);
  CHECK_THROWS_AS((void)fit_line(x2, y2, std::vector<double>{1.0, 0.0}), std::invalid_argument);
}

TEST_CASE("weighted line fit: slope error matches the scatter over repeats") {
  // y = 0.5 + 2 x + sigma_i z with very different sigma_i. Over M repeats the sample sd of the
  // slope has relative error 1/sqrt(2(M-1)) = 2.2 % for M = 1000; tolerance 10 %.
  const std::vector<double> x{0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> s{0.1, 0.5, 0.2, 1.0, 0.3, 0.1, 2.0, 0.4};
  const counter_rng rng(5);
  std::vector<double> slopes;
  double reported = 0.0;
  for (std::uint64_t m = 0; m < 1000; ++m) {
    std::vector<double> y(x.size());
    for (std::size_t i = 0; i < x.size(); i += 4) {
      const auto z = rng.normal4(m, i, 0);
      for (std::size_t k = 0; k < 4; ++k) y[i + k] = 0.5 + 2.0 * x[i + k] + s[i + k] * z.z[k];
    }
    const auto f = fit_line(x, y, s);
    slopes.push_back(f.slope);
    reported = f.slope_error;  // depends on x and sigma only
  }
  CHECK(std::sqrt(variance(slopes)) == doctest::Approx(reported).epsilon(0.10));
  CHECK(std::abs(mean(slopes) - 2.0) < 4.0 * reported / std::sqrt(1000.0));
}

TEST_CASE("ratio propagation and jackknife ratio") {
  const auto r = ratio({6.0, 0.3}, {2.0, 0.1});
  CHECK(r.value == doctest::Approx(3.0));
  CHECK(r.error == doctest::Approx(3.0 * std::hypot(0.05, 0.05)));
  // Fully correlated relative errors cancel: cov = sa sb.
  const auto rc = ratio({6.0, 0.3}, {2.0, 0.1}, 0.03);
  CHECK(rc.error == doctest::Approx(0.0).epsilon(1e-9));

  // a = 2 b realisation by realisation: the jackknife ratio is exactly 2 with zero error, while
  // propagation as if independent would report a finite error.
  const auto x = normal_sample(9, 30);
  auto fb = [&](const std::vector<int>& idx) { return 5.0 + subset_mean(x, idx); };
  auto fa = [&](const std::vector<int>& idx) { return 2.0 * fb(idx); };
  const auto ja = jackknife(30, fa), jb = jackknife(30, fb);
  const auto jr = jackknife_ratio(ja, jb);
  CHECK(jr.value == doctest::Approx(2.0));
  CHECK(jr.error < 1e-12);
  CHECK(ratio(ja.as_estimate(), jb.as_estimate()).error > 1e-3);
  resampled_estimate shorter = jb;
  shorter.samples.pop_back();
  CHECK_THROWS_AS((void)jackknife_ratio(ja, shorter), std::invalid_argument);
}

TEST_CASE("compare: z-score and agreement flag") {
  const auto c = compare({1.0, 0.3}, {0.5, 0.4}, 2.0);
  CHECK(c.difference == doctest::Approx(0.5));
  CHECK(c.error == doctest::Approx(0.5));
  CHECK(c.z == doctest::Approx(1.0));
  CHECK(c.agree);
  CHECK_FALSE(compare({1.0, 0.03}, {0.5, 0.04}, 3.0).agree);
  CHECK_THROWS_AS((void)compare({1, 1}, {1, 1}, 0.0), std::invalid_argument);
  // An error that is not available: no verdict (not an infinite z).
  const auto none = compare({1.0, std::nan("")}, {0.5, 0.1});
  CHECK(std::isnan(none.z));
  CHECK_FALSE(none.agree);
}
