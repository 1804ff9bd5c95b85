#pragma once
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "edwards/core/rng.hpp"

namespace edwards {

// A value with its one-sigma statistical error.
struct estimate {
  double value = 0.0;
  double error = 0.0;
};

// Plain sample statistics. All throw std::invalid_argument on too few samples.
[[nodiscard]] double mean(std::span<const double> x);            // needs n >= 1
[[nodiscard]] double variance(std::span<const double> x);        // unbiased (n - 1), needs n >= 2
[[nodiscard]] double standard_error(std::span<const double> x);  // sqrt(variance / n), needs n >= 2
[[nodiscard]] estimate mean_estimate(std::span<const double> x); // {mean, standard_error}

// Result of a resampling method (jackknife or bootstrap). value is the estimator on the full
// data (not bias corrected: the correction adds noise and the biases here are O(1/n)); samples
// are the per-resample values, kept so that estimators built from the same deletions (ratios
// between species sharing realisations) can be combined later.
struct resampled_estimate {
  double value = 0.0;
  double error = 0.0;
  double bias = 0.0;  // jackknife: (n-1)(mean(samples) - value); bootstrap: mean(samples) - value
  std::vector<double> samples;

  [[nodiscard]] estimate as_estimate() const { return {value, error}; }
  [[nodiscard]] double bias_corrected() const { return value - bias; }
};

// An estimator of a scalar from a subset of blocks (realisations, time origins). The vector
// holds the indices of the blocks to use, in increasing order for the jackknife and with
// repetitions for the bootstrap.
using subset_estimator = std::function<double(const std::vector<int>& included)>;

template <class F>
concept subset_estimator_like = std::invocable<F&, const std::vector<int>&> &&
    std::convertible_to<std::invoke_result_t<F&, const std::vector<int>&>, double>;

// Jackknife from already computed delete-one values theta_i (i = deleted block) and the full
// estimate: error^2 = (n-1)/n sum_i (theta_i - mean theta)^2. Needs n >= 2.
[[nodiscard]] resampled_estimate jackknife_from_samples(double full, std::vector<double> leave_one_out);

// Delete-one jackknife over n_blocks blocks: f is called once on all blocks and once per
// deleted block. Valid for smooth functions of means (slopes of mean curves, ratios).
template <subset_estimator_like F>
[[nodiscard]] resampled_estimate jackknife(int n_blocks, F&& f) {
  if (n_blocks < 2)
    throw std::invalid_argument("jackknife: n_blocks = " + std::to_string(n_blocks) + ", needs >= 2");
  std::vector<int> all(static_cast<std::size_t>(n_blocks));
  for (int i = 0; i < n_blocks; ++i) all[static_cast<std::size_t>(i)] = i;
  const double full = static_cast<double>(f(all));
  std::vector<double> loo;
  loo.reserve(all.size());
  std::vector<int> kept(all.size() - 1);
  for (int deleted = 0; deleted < n_blocks; ++deleted) {
    std::size_t j = 0;
    for (int i = 0; i < n_blocks; ++i)
      if (i != deleted) kept[j++] = i;
    loo.push_back(static_cast<double>(f(kept)));
  }
  return jackknife_from_samples(full, std::move(loo));
}
[[nodiscard]] resampled_estimate jackknife(int n_blocks, const subset_estimator& f);

// Stream for bootstrap draws: far from the small stream numbers in core/rng.hpp so resampling
// never reuses a simulation's noise even with the same seed.
inline constexpr std::uint64_t bootstrap_stream = 0x626f6f7473747270ULL;  // "bootstrp"

// Nonparametric bootstrap over n_blocks blocks: each of `resamples` draws picks n_blocks
// indices with replacement. Draw b, pick k uses rng.uniform4(b, k / 4, stream).u[k % 4], so the
// result depends only on (seed, stream, n_blocks, resamples). error = sample standard deviation
// of the resampled values.
template <subset_estimator_like F>
[[nodiscard]] resampled_estimate bootstrap(int n_blocks, F&& f, int resamples, const counter_rng& rng,
                                           std::uint64_t stream = bootstrap_stream) {
  if (n_blocks < 1)
    throw std::invalid_argument("bootstrap: n_blocks = " + std::to_string(n_blocks) + ", needs >= 1");
  if (resamples < 2)
    throw std::invalid_argument("bootstrap: resamples = " + std::to_string(resamples) + ", needs >= 2");
  std::vector<int> pick(static_cast<std::size_t>(n_blocks));
  for (int i = 0; i < n_blocks; ++i) pick[static_cast<std::size_t>(i)] = i;
  resampled_estimate r;
  r.value = static_cast<double>(f(pick));
  r.samples.reserve(static_cast<std::size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    for (int k = 0; k < n_blocks; ++k) {
      const auto u = rng.uniform4(static_cast<std::uint64_t>(b), static_cast<std::uint64_t>(k / 4), stream);
      const int idx = static_cast<int>(u.u[k % 4] * n_blocks);
      pick[static_cast<std::size_t>(k)] = idx < n_blocks ? idx : n_blocks - 1;
    }
    r.samples.push_back(static_cast<double>(f(pick)));
  }
  const double m = mean(r.samples);
  r.error = std::sqrt(variance(r.samples));
  r.bias = m - r.value;
  return r;
}

// Least-squares straight line y = intercept + slope x.
struct line_fit {
  double intercept = 0.0;
  double slope = 0.0;
  double intercept_error = 0.0;
  double slope_error = 0.0;
  double covariance = 0.0;  // cov(intercept, slope)
  double chi2 = 0.0;        // weighted: sum ((y - fit) / sigma)^2; unweighted: sum of squared residuals
  int dof = 0;              // points - 2
  [[nodiscard]] double at(double x) const { return intercept + slope * x; }
};

// Unweighted fit. Errors assume independent residuals of equal variance RSS / (n - 2); with
// n == 2 the line is exact and the errors are NaN. Needs n >= 2 and at least two distinct x.
[[nodiscard]] line_fit fit_line(std::span<const double> x, std::span<const double> y);
// Weighted fit with known absolute errors sigma_y > 0 (weights 1 / sigma^2); the parameter
// errors come from sigma_y alone, not rescaled by chi2 / dof.
[[nodiscard]] line_fit fit_line(std::span<const double> x, std::span<const double> y,
                                std::span<const double> sigma_y);

// a / b with first-order error propagation; covariance = cov(a, b) (0 for independent estimates).
[[nodiscard]] estimate ratio(estimate a, estimate b, double covariance = 0.0);
// a / b when both come from the same jackknife deletions: ratio_i = a_i / b_i per deletion, so
// correlations between a and b (shared realisations) are accounted for.
[[nodiscard]] resampled_estimate jackknife_ratio(const resampled_estimate& a, const resampled_estimate& b);

// Difference of two independent estimates: z = (a - b) / sqrt(sa^2 + sb^2); agree when |z| <= k_sigma.
// An error that is NaN (not available) gives z = NaN and agree = false: no verdict.
struct comparison {
  double difference = 0.0;
  double error = 0.0;
  double z = 0.0;
  double k_sigma = 2.0;
  bool agree = true;
};
[[nodiscard]] comparison compare(estimate a, estimate b, double k_sigma = 2.0);

}  // namespace edwards
