#include "edwards/analysis/thermodynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/core.h>

namespace edwards {

namespace {

// int f d ln T over [a, b], f = Var/T, taking f a power law of T between the two levels (exact
// for a harmonic system, f ~ T, and for any heat capacity that is a power of T; the trapezoid
// rule in ln T is 10 % off at a spacing of ln 3); the trapezoid when f changes sign or is flat.
// The error propagates the variances' errors as for the trapezoid.
estimate integral(const energy_level& a, const energy_level& b) {
  const double h = std::log(b.temperature) - std::log(a.temperature);
  const double fa = a.variance.value / a.temperature, fb = b.variance.value / b.temperature;
  const double ea = a.variance.error / a.temperature, eb = b.variance.error / b.temperature;
  const double error = 0.5 * std::abs(h) * std::hypot(ea, eb);
  if (fa > 0.0 && fb > 0.0 && std::abs(std::log(fb / fa)) > 1e-9) {
    const double p = std::log(fb / fa) / h;
    return {(fb - fa) / p, error};
  }
  return {0.5 * h * (fa + fb), error};
}

}  // namespace

std::vector<fluctuation_check> check_fluctuations(std::span<const energy_level> levels, double k_sigma) {
  if (levels.size() < 2)
    throw std::invalid_argument(fmt::format("check_fluctuations: {} levels; accepted: >= 2", levels.size()));
  for (std::size_t k = 0; k < levels.size(); ++k) {
    if (!(levels[k].temperature > 0.0 && std::isfinite(levels[k].temperature)))
      throw std::invalid_argument(
          fmt::format("check_fluctuations: temperature[{}] = {}; accepted: finite, > 0", k, levels[k].temperature));
    if (k > 0 && levels[k].temperature == levels[k - 1].temperature)
      throw std::invalid_argument(fmt::format("check_fluctuations: temperature[{}] = temperature[{}] = {}; accepted: distinct",
                                              k, k - 1, levels[k].temperature));
  }
  std::vector<fluctuation_check> out;
  const std::size_t n = levels.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? n - 1 : k + 1;
    fluctuation_check c;
    c.temperature = levels[k].temperature;
    c.measured_change = {levels[hi].mean.value - levels[lo].mean.value,
                         std::hypot(levels[hi].mean.error, levels[lo].mean.error)};
    estimate pred{0.0, 0.0};
    for (std::size_t j = lo; j < hi; ++j) {
      const auto part = integral(levels[j], levels[j + 1]);
      pred.value += part.value;
      pred.error = std::hypot(pred.error, part.error);
    }
    c.predicted_change = pred;
    // No fluctuations at all (every sample the same E, e.g. one family of identical copies): the
    // check has nothing to compare with, so it says so (NaN, not consistent) instead of throwing
    // away the run's results.
    if (c.predicted_change.value == 0.0) {
      c.ratio = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
      c.z = std::numeric_limits<double>::quiet_NaN();
      c.consistent = false;
      out.push_back(c);
      continue;
    }
    c.ratio = ratio(c.measured_change, c.predicted_change);
    c.z = c.ratio.error > 0.0 ? (c.ratio.value - 1.0) / c.ratio.error : 0.0;
    c.consistent = std::isfinite(c.ratio.value) && std::abs(c.z) <= k_sigma;
    out.push_back(c);
  }
  return out;
}

block_moments moments_over_blocks(std::span<const double> x, std::span<const std::size_t> block, int resamples,
                                  std::uint64_t seed) {
  if (x.size() != block.size())
    throw std::invalid_argument(fmt::format("moments_over_blocks: {} samples, {} block labels", x.size(), block.size()));
  if (x.size() < 2) throw std::invalid_argument(fmt::format("moments_over_blocks: {} samples; accepted: >= 2", x.size()));
  // Relabel blocks 0..B-1 in order of first appearance.
  std::vector<std::size_t> labels(block.begin(), block.end());
  std::vector<std::size_t> sorted = labels;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::vector<std::vector<double>> by_block(sorted.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto b = static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), labels[i]) - sorted.begin());
    by_block[b].push_back(x[i]);
  }
  auto moments = [&](const std::vector<int>& pick, bool want_variance) {
    double s = 0.0, s2 = 0.0, n = 0.0;
    for (int b : pick)
      for (double v : by_block[static_cast<std::size_t>(b)]) {
        s += v;
        s2 += v * v;
        n += 1.0;
      }
    const double m = s / n;
    if (!want_variance) return m;
    return n > 1.0 ? (s2 - n * m * m) / (n - 1.0) : 0.0;
  };
  block_moments out;
  out.samples = x.size();
  out.blocks = by_block.size();
  const counter_rng rng(seed);
  if (out.blocks >= 2) {
    const auto m = bootstrap(static_cast<int>(out.blocks), [&](const std::vector<int>& p) { return moments(p, false); },
                             resamples, rng);
    const auto v = bootstrap(static_cast<int>(out.blocks), [&](const std::vector<int>& p) { return moments(p, true); },
                             resamples, rng);
    out.mean = m.as_estimate();
    out.variance = v.as_estimate();
  } else {
    // One block: no independent copies, so no error can be given.
    std::vector<int> all{0};
    out.mean = {moments(all, false), std::nan("")};
    out.variance = {moments(all, true), std::nan("")};
  }
  return out;
}

crossing find_crossing(std::span<const double> temperature, std::span<const double> energy, double target) {
  crossing c;
  if (temperature.size() != energy.size() || temperature.size() < 2) {
    c.note = "fewer than two levels";
    return c;
  }
  for (std::size_t k = 0; k + 1 < temperature.size(); ++k) {
    const double e0 = energy[k], e1 = energy[k + 1];
    if ((e0 - target) * (e1 - target) > 0.0) continue;
    if (e0 == e1) continue;
    const double u = (target - e0) / (e1 - e0);
    const double l0 = std::log(temperature[k]), l1 = std::log(temperature[k + 1]);
    c.found = true;
    c.temperature = std::exp(l0 + u * (l1 - l0));
    c.lower = k;
    return c;
  }
  const auto [lo, hi] = std::minmax_element(energy.begin(), energy.end());
  c.note = target < *lo ? fmt::format("target {:.4g} below the curve (min {:.4g})", target, *lo)
                        : target > *hi ? fmt::format("target {:.4g} above the curve (max {:.4g})", target, *hi)
                                       : std::string("the curve does not cross the target between two levels");
  return c;
}

}  // namespace edwards
