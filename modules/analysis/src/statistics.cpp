#include "edwards/analysis/statistics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace edwards {

namespace {

void need(std::size_t n, std::size_t at_least, const char* what) {
  if (n < at_least)
    throw std::invalid_argument(fmt::format("{}: {} samples, needs >= {}", what, n, at_least));
}

}  // namespace

double mean(std::span<const double> x) {
  need(x.size(), 1, "mean");
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double variance(std::span<const double> x) {
  need(x.size(), 2, "variance");
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);  // two-pass: no cancellation for large means
  return s / static_cast<double>(x.size() - 1);
}

double standard_error(std::span<const double> x) {
  need(x.size(), 2, "standard_error");
  return std::sqrt(variance(x) / static_cast<double>(x.size()));
}

estimate mean_estimate(std::span<const double> x) { return {mean(x), standard_error(x)}; }

resampled_estimate jackknife_from_samples(double full, std::vector<double> leave_one_out) {
  need(leave_one_out.size(), 2, "jackknife_from_samples");
  const double n = static_cast<double>(leave_one_out.size());
  const double m = mean(leave_one_out);
  double s = 0.0;
  for (double v : leave_one_out) s += (v - m) * (v - m);
  resampled_estimate r;
  r.value = full;
  r.error = std::sqrt((n - 1.0) / n * s);
  r.bias = (n - 1.0) * (m - full);
  r.samples = std::move(leave_one_out);
  return r;
}

resampled_estimate jackknife(int n_blocks, const subset_estimator& f) {
  if (!f) throw std::invalid_argument("jackknife: estimator is empty");
  return jackknife<const subset_estimator&>(n_blocks, f);
}

namespace {

line_fit fit_weighted(std::span<const double> x, std::span<const double> y, std::span<const double> w,
                      bool absolute_weights) {
  const std::size_t n = x.size();
  if (y.size() != n)
    throw std::invalid_argument(fmt::format("fit_line: x has {} points but y has {}", n, y.size()));
  need(n, 2, "fit_line");
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sw += w[i];
    sx += w[i] * x[i];
    sy += w[i] * y[i];
  }
  const double xm = sx / sw, ym = sy / sw;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += w[i] * (x[i] - xm) * (x[i] - xm);
    sxy += w[i] * (x[i] - xm) * (y[i] - ym);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("fit_line: all x values are equal, slope undefined");
  line_fit f;
  f.slope = sxy / sxx;
  f.intercept = ym - f.slope * xm;
  f.dof = static_cast<int>(n) - 2;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - f.at(x[i]);
    f.chi2 += w[i] * r * r;
  }
  // Parameter covariance (X^T W X)^-1, scaled by the residual variance when the weights are not
  // absolute (unweighted fit: s^2 = RSS / (n - 2)).
  double scale = 1.0;
  if (!absolute_weights)
    scale = f.dof > 0 ? f.chi2 / f.dof : std::numeric_limits<double>::quiet_NaN();
  f.slope_error = std::sqrt(scale / sxx);
  f.intercept_error = std::sqrt(scale * (1.0 / sw + xm * xm / sxx));
  f.covariance = -scale * xm / sxx;
  return f;
}

}  // namespace

line_fit fit_line(std::span<const double> x, std::span<const double> y) {
  const std::vector<double> w(x.size(), 1.0);
  return fit_weighted(x, y, w, false);
}

line_fit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> sigma_y) {
  if (sigma_y.size() != x.size())
    throw std::invalid_argument(
        fmt::format("fit_line: x has {} points but sigma_y has {}", x.size(), sigma_y.size()));
  std::vector<double> w(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(sigma_y[i] > 0.0) || !std::isfinite(sigma_y[i]))
      throw std::invalid_argument(
          fmt::format("fit_line: sigma_y[{}] = {}, accepted: finite and > 0", i, sigma_y[i]));
    w[i] = 1.0 / (sigma_y[i] * sigma_y[i]);
  }
  return fit_weighted(x, y, w, true);
}

estimate ratio(estimate a, estimate b, double covariance) {
  if (b.value == 0.0) throw std::invalid_argument("ratio: denominator value = 0");
  const double r = a.value / b.value;
  // var(a/b) ~ r^2 [ (sa/a)^2 + (sb/b)^2 - 2 cov / (a b) ], written without dividing by a.
  const double var = (a.error * a.error + r * r * b.error * b.error - 2.0 * r * covariance) /
                     (b.value * b.value);
  return {r, std::sqrt(std::max(var, 0.0))};
}

resampled_estimate jackknife_ratio(const resampled_estimate& a, const resampled_estimate& b) {
  if (a.samples.size() != b.samples.size())
    throw std::invalid_argument(fmt::format(
        "jackknife_ratio: numerator has {} deletions but denominator has {}; they must come from "
        "the same deletions",
        a.samples.size(), b.samples.size()));
  if (b.value == 0.0) throw std::invalid_argument("jackknife_ratio: denominator value = 0");
  std::vector<double> r(a.samples.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = a.samples[i] / b.samples[i];
  return jackknife_from_samples(a.value / b.value, std::move(r));
}

comparison compare(estimate a, estimate b, double k_sigma) {
  if (!(k_sigma > 0.0))
    throw std::invalid_argument(fmt::format("compare: k_sigma = {}, accepted: > 0", k_sigma));
  comparison c;
  c.difference = a.value - b.value;
  c.error = std::hypot(a.error, b.error);
  c.k_sigma = k_sigma;
  if (std::isnan(c.error)) {
    // An error that cannot be given (one block, one family): no verdict either way.
    c.z = std::numeric_limits<double>::quiet_NaN();
    c.agree = false;
    return c;
  }
  if (c.error > 0.0) {
    c.z = c.difference / c.error;
  } else {
    c.z = c.difference == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), c.difference);
  }
  c.agree = std::abs(c.z) <= k_sigma;
  return c;
}

}  // namespace edwards
