#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fdt_detail.hpp"

namespace edwards::fdt_detail {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// First index with lag >= t (lag.size() if none).
std::size_t first_at_or_after(const std::vector<double>& lag, double t) {
  return static_cast<std::size_t>(std::lower_bound(lag.begin(), lag.end(), t) - lag.begin());
}
}  // namespace

std::size_t upper_index(const std::vector<double>& lag, const std::optional<double>& t_max) {
  if (!t_max) return lag.size() - 1;
  const auto it = std::upper_bound(lag.begin(), lag.end(), *t_max);
  if (it == lag.begin())
    throw std::invalid_argument(
        fmt::format("fdt window: t_max = {}, accepted: >= the first lag {}", *t_max, lag.front()));
  return static_cast<std::size_t>(it - lag.begin()) - 1;
}

mean_curves make_mean_curves(const fdt_component_data& c) {
  const Eigen::Index r_count = c.correlation.rows(), k_count = c.correlation.cols();
  mean_curves m;
  m.chi.resize(r_count + 1, k_count);
  m.msd.resize(r_count + 1, k_count);
  const Eigen::RowVectorXd sum_chi = c.response.colwise().sum(), sum_msd = c.correlation.colwise().sum();
  const double n = static_cast<double>(r_count);
  m.chi.row(0) = sum_chi / n;
  m.msd.row(0) = sum_msd / n;
  for (Eigen::Index r = 0; r < r_count; ++r) {
    m.chi.row(1 + r) = (sum_chi - c.response.row(r)) / (n - 1.0);
    m.msd.row(1 + r) = (sum_msd - c.correlation.row(r)) / (n - 1.0);
  }
  return m;
}

mean_curves make_group_curves(const fdt_component_data& c, const std::vector<std::size_t>& group, std::size_t groups) {
  const Eigen::Index r_count = c.correlation.rows(), k_count = c.correlation.cols();
  mean_curves m;
  m.chi.resize(static_cast<Eigen::Index>(groups) + 1, k_count);
  m.msd.resize(static_cast<Eigen::Index>(groups) + 1, k_count);
  const Eigen::RowVectorXd sum_chi = c.response.colwise().sum(), sum_msd = c.correlation.colwise().sum();
  m.chi.row(0) = sum_chi / static_cast<double>(r_count);
  m.msd.row(0) = sum_msd / static_cast<double>(r_count);
  for (std::size_t g = 0; g < groups; ++g) {
    Eigen::RowVectorXd chi = sum_chi, msd = sum_msd;
    double n = static_cast<double>(r_count);
    for (Eigen::Index r = 0; r < r_count; ++r)
      if (group[static_cast<std::size_t>(r)] == g) {
        chi -= c.response.row(r);
        msd -= c.correlation.row(r);
        n -= 1.0;
      }
    m.chi.row(static_cast<Eigen::Index>(g) + 1) = chi / n;
    m.msd.row(static_cast<Eigen::Index>(g) + 1) = msd / n;
  }
  return m;
}

fdt_window fixed_window(const std::vector<double>& lag, const fdt_window_options& o) {
  fdt_window w;
  w.automatic = false;
  w.last = upper_index(lag, o.t_max);
  w.first = first_at_or_after(lag, o.min_fraction * lag[w.last]);
  if (w.first > w.last || w.last - w.first < 1)
    throw std::invalid_argument(fmt::format(
        "fdt window: the fixed window [{}, {}] holds fewer than 2 lags; lower min_fraction ({}) or give t_min",
        o.min_fraction * lag[w.last], lag[w.last], o.min_fraction));
  w.t_min = lag[w.first];
  w.t_max = lag[w.last];
  w.t_settle = w.t_min;
  w.reference_slope = nan;
  return w;
}

double slope(const double* x, const double* y, std::size_t n) {
  double xm = 0.0, ym = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    xm += x[i];
    ym += y[i];
  }
  xm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - xm) * (x[i] - xm);
    sxy += (x[i] - xm) * (y[i] - ym);
  }
  return sxx > 0.0 ? sxy / sxx : nan;
}

resampled_estimate window_slope(const mean_curves& m, std::size_t first, std::size_t last) {
  const std::size_t n = last - first + 1;
  auto row_slope = [&](Eigen::Index i) { return slope(m.chi.row(i).data() + first, m.msd.row(i).data() + first, n); };
  const double full = row_slope(0);
  if (std::isnan(full))
    throw std::invalid_argument(fmt::format(
        "fdt: the mean response chi is constant over lags {}..{}; the slope dB/dchi is undefined", first, last));
  std::vector<double> loo(static_cast<std::size_t>(m.realisations()));
  for (Eigen::Index r = 0; r < m.realisations(); ++r) loo[static_cast<std::size_t>(r)] = row_slope(1 + r);
  return jackknife_from_samples(full, std::move(loo));
}

row_matrix local_slopes(const mean_curves& m, int h, std::size_t k_hi) {
  const auto hw = static_cast<std::size_t>(h);
  row_matrix out = row_matrix::Constant(m.chi.rows(), m.chi.cols(), nan);
  for (std::size_t k = hw; k + hw <= k_hi; ++k)
    for (Eigen::Index i = 0; i < m.chi.rows(); ++i)
      out(i, static_cast<Eigen::Index>(k)) =
          slope(m.chi.row(i).data() + (k - hw), m.msd.row(i).data() + (k - hw), 2 * hw + 1);
  return out;
}

fdt_window choose_window(const std::vector<double>& lag, const mean_curves& m, const row_matrix& local, int h,
                         const fdt_window_options& o) {
  const std::size_t k_hi = upper_index(lag, o.t_max);
  const double t_hi = lag[k_hi];
  fdt_window w;
  w.last = k_hi;
  if (o.t_min) {
    w.automatic = false;
    w.first = first_at_or_after(lag, *o.t_min);
    if (w.first > k_hi || k_hi - w.first < 1)
      throw std::invalid_argument(fmt::format(
          "fdt window: t_min = {} with t_max = {} leaves {} lag(s), needs >= 2", *o.t_min, t_hi,
          w.first > k_hi ? 0 : k_hi - w.first + 1));
    w.t_settle = lag[w.first];
    w.reference_slope = nan;
  } else {
    if (k_hi < 1)
      throw std::invalid_argument(fmt::format("fdt window: t_max = {} leaves 1 lag, needs >= 2", t_hi));
    // 1. Reference slope on the last part of [0, t_hi], at least two lags.
    const std::size_t k_ref = std::min(first_at_or_after(lag, (1.0 - o.reference_fraction) * t_hi), k_hi - 1);
    const resampled_estimate ref = window_slope(m, k_ref, k_hi);
    w.reference_slope = ref.value;
    // 2.-3. Walk back from the reference window while the local slope stays settled.
    const auto hw = static_cast<std::size_t>(h);
    auto settled_at = [&](std::size_t k) {
      const auto kk = static_cast<Eigen::Index>(k);
      const double s = local(0, kk);
      if (std::isnan(s)) return false;
      std::vector<double> d(ref.samples.size());
      for (std::size_t r = 0; r < d.size(); ++r) d[r] = local(static_cast<Eigen::Index>(1 + r), kk) - ref.samples[r];
      const double sigma = jackknife_from_samples(s - ref.value, std::move(d)).error;
      return std::abs(s - ref.value) <= std::max(o.settle_tolerance * std::abs(ref.value), o.settle_sigmas * sigma);
    };
    std::optional<std::size_t> k_settle;
    if (k_hi >= 2 * hw) {
      const std::size_t k_top = std::min(k_ref, k_hi - hw);
      for (std::size_t k = k_top + 1; k-- > hw;) {
        if (!settled_at(k)) break;
        k_settle = k;
      }
    }
    w.settled = k_settle.has_value();
    w.t_settle = lag[k_settle.value_or(k_ref)];
    // 4. Not earlier than min_fraction of t_hi.
    const double t_start = std::max(o.min_fraction * t_hi, w.t_settle);
    w.first = first_at_or_after(lag, t_start);
    if (w.first > k_hi || k_hi - w.first < 1)
      throw std::invalid_argument(fmt::format(
          "fdt window: the automatic window [{}, {}] holds fewer than 2 lags; lower min_fraction ({}) or "
          "give t_min",
          t_start, t_hi, o.min_fraction));
  }
  w.t_min = lag[w.first];
  w.t_max = lag[w.last];
  return w;
}

}  // namespace edwards::fdt_detail
