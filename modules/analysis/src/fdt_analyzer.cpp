#include "edwards/analysis/fdt_analyzer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "fdt_detail.hpp"

namespace edwards {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void check_range(bool ok, const char* field, double value, const char* accepted) {
  if (!ok) throw std::invalid_argument(fmt::format("fdt_options: {} = {}, accepted: {}", field, value, accepted));
}

void validate(const fdt_options& o) {
  check_range(o.einstein_factor > 0.0 && std::isfinite(o.einstein_factor), "einstein_factor", o.einstein_factor,
              "finite and > 0");
  const auto& w = o.window;
  check_range(w.min_fraction >= 0.0 && w.min_fraction < 1.0, "window.min_fraction", w.min_fraction, "[0, 1)");
  check_range(w.reference_fraction > 0.0 && w.reference_fraction <= 1.0, "window.reference_fraction",
              w.reference_fraction, "(0, 1]");
  check_range(w.settle_tolerance > 0.0, "window.settle_tolerance", w.settle_tolerance, "> 0");
  check_range(w.settle_sigmas >= 0.0, "window.settle_sigmas", w.settle_sigmas, ">= 0");
  check_range(w.local_half_width >= 0, "window.local_half_width", w.local_half_width, ">= 0 (0 = automatic)");
  check_range(o.short_time_lags >= 2, "short_time_lags", o.short_time_lags, ">= 2");
  if (w.t_min && w.t_max && !(*w.t_min < *w.t_max))
    throw std::invalid_argument(
        fmt::format("fdt_options: window.t_min = {} with window.t_max = {}, accepted: t_min < t_max", *w.t_min, *w.t_max));
}

// Returns R.
Eigen::Index validate(const fdt_data& d) {
  const auto k_count = static_cast<Eigen::Index>(d.lag.size());
  if (k_count < 3) throw std::invalid_argument(fmt::format("fdt_data: lag has {} values, needs >= 3", k_count));
  for (std::size_t k = 0; k < d.lag.size(); ++k) {
    if (!std::isfinite(d.lag[k]) || d.lag[k] < 0.0)
      throw std::invalid_argument(fmt::format("fdt_data: lag[{}] = {}, accepted: finite and >= 0", k, d.lag[k]));
    if (k > 0 && !(d.lag[k] > d.lag[k - 1]))
      throw std::invalid_argument(fmt::format("fdt_data: lag[{}] = {} after lag[{}] = {}, accepted: strictly increasing",
                                              k, d.lag[k], k - 1, d.lag[k - 1]));
  }
  if (d.components.empty()) throw std::invalid_argument("fdt_data: components is empty, needs >= 1");
  const Eigen::Index r_count = d.components.front().correlation.rows();
  if (r_count < 2)
    throw std::invalid_argument(fmt::format(
        "fdt_data: component '{}' has {} realisation(s), needs >= 2 for the jackknife", d.components.front().name,
        r_count));
  std::set<std::string> names;
  for (const auto& c : d.components) {
    if (c.name.empty() || !names.insert(c.name).second)
      throw std::invalid_argument(fmt::format("fdt_data: component name '{}' is empty or repeated", c.name));
    for (const auto* m : {&c.correlation, &c.response}) {
      const char* what = m == &c.correlation ? "correlation" : "response";
      if (m->rows() != r_count || m->cols() != k_count)
        throw std::invalid_argument(fmt::format(
            "fdt_data: component '{}' {} is {} x {}, accepted: realisations x lags = {} x {} (all components share "
            "the realisations)",
            c.name, what, m->rows(), m->cols(), r_count, k_count));
      if (!m->allFinite())
        throw std::invalid_argument(fmt::format("fdt_data: component '{}' {} has non-finite values", c.name, what));
    }
  }
  if (!d.group.empty()) {
    if (d.group.size() != static_cast<std::size_t>(r_count))
      throw std::invalid_argument(fmt::format("fdt_data: group has {} entries, accepted: one per realisation ({})",
                                              d.group.size(), r_count));
    const std::size_t g_count = *std::max_element(d.group.begin(), d.group.end()) + 1;
    std::vector<int> used(g_count, 0);
    for (const auto g : d.group) used[g] = 1;
    for (std::size_t g = 0; g < g_count; ++g)
      if (!used[g])
        throw std::invalid_argument(fmt::format(
            "fdt_data: group {} has no realisation, accepted: groups numbered 0 .. G - 1, each non-empty", g));
  }
  return r_count;
}

resampled_estimate scaled(resampled_estimate e, double factor) {
  e.value *= factor;
  e.error *= std::abs(factor);
  e.bias *= factor;
  for (double& s : e.samples) s *= factor;
  return e;
}

std::vector<double> row(const fdt_detail::row_matrix& m, Eigen::Index i) {
  return {m.row(i).data(), m.row(i).data() + m.cols()};
}

std::vector<double> column_standard_errors(const Eigen::MatrixXd& x) {
  const double n = static_cast<double>(x.rows());
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::RowVectorXd var = (x.rowwise() - mean).colwise().squaredNorm() / (n - 1.0);
  std::vector<double> se(static_cast<std::size_t>(x.cols()));
  for (Eigen::Index k = 0; k < x.cols(); ++k) se[static_cast<std::size_t>(k)] = std::sqrt(var(k) / n);
  return se;
}

line_fit fit_rows(const fdt_detail::mean_curves& m, std::size_t first, std::size_t last) {
  const std::size_t n = last - first + 1;
  return fit_line(std::span<const double>(m.chi.row(0).data() + first, n),
                  std::span<const double>(m.msd.row(0).data() + first, n));
}

}  // namespace

fdt_data fdt_data::from_series(const std::vector<series>& correlation, const std::vector<series>& response,
                               std::span<const double> origin_times) {
  if (correlation.size() != response.size())
    throw std::invalid_argument(fmt::format("fdt_data::from_series: {} correlation series but {} response series",
                                            correlation.size(), response.size()));
  if (correlation.empty()) throw std::invalid_argument("fdt_data::from_series: no realisations");
  if (!origin_times.empty() && origin_times.size() != correlation.size())
    throw std::invalid_argument(fmt::format("fdt_data::from_series: {} origin times for {} realisations",
                                            origin_times.size(), correlation.size()));
  const auto& cols = correlation.front().columns;
  const Eigen::Index k_count = correlation.front().samples();
  const auto r_count = static_cast<Eigen::Index>(correlation.size());
  const auto c_count = static_cast<Eigen::Index>(cols.size());
  auto lag_of = [&](const series& s, std::size_t r, Eigen::Index k) {
    return s.time[static_cast<std::size_t>(k)] - (origin_times.empty() ? 0.0 : origin_times[r]);
  };
  fdt_data d;
  for (Eigen::Index k = 0; k < k_count; ++k) d.lag.push_back(lag_of(correlation.front(), 0, k));
  double scale = 0.0;
  for (double t : d.lag) scale = std::max(scale, std::abs(t));
  for (Eigen::Index c = 0; c < c_count; ++c)
    d.components.push_back({cols[static_cast<std::size_t>(c)], Eigen::MatrixXd(r_count, k_count),
                            Eigen::MatrixXd(r_count, k_count)});
  for (std::size_t r = 0; r < correlation.size(); ++r) {
    for (const series* s : {&correlation[r], &response[r]}) {
      if (s->columns != cols || s->samples() != k_count || s->values.rows() != k_count || s->values.cols() != c_count)
        throw std::invalid_argument(fmt::format(
            "fdt_data::from_series: realisation {} series '{}' has {} samples and columns [{}], accepted: {} samples "
            "and columns [{}] as the first correlation series",
            r, s->name, s->samples(), fmt::join(s->columns, ", "), k_count, fmt::join(cols, ", ")));
      for (Eigen::Index k = 0; k < k_count; ++k)
        if (std::abs(lag_of(*s, r, k) - d.lag[static_cast<std::size_t>(k)]) > 1e-9 * scale)
          throw std::invalid_argument(fmt::format(
              "fdt_data::from_series: realisation {} series '{}' lag[{}] = {}, accepted: {} (a common lag grid)", r,
              s->name, k, lag_of(*s, r, k), d.lag[static_cast<std::size_t>(k)]));
    }
    const auto ri = static_cast<Eigen::Index>(r);
    for (Eigen::Index c = 0; c < c_count; ++c) {
      d.components[static_cast<std::size_t>(c)].correlation.row(ri) = correlation[r].values.col(c).transpose();
      d.components[static_cast<std::size_t>(c)].response.row(ri) = response[r].values.col(c).transpose();
    }
  }
  return d;
}

fdt_analyzer::fdt_analyzer(fdt_options options) : options_(std::move(options)) { validate(options_); }

fdt_result fdt_analyzer::analyze(const fdt_data& data) const {
  const Eigen::Index r_count = validate(data);
  const auto& o = options_;
  fdt_result res;
  res.lag = data.lag;
  res.realisations = static_cast<int>(r_count);
  res.einstein_factor = o.einstein_factor;
  const std::size_t g_count =
      data.group.empty() ? static_cast<std::size_t>(r_count) : *std::max_element(data.group.begin(), data.group.end()) + 1;
  res.groups = static_cast<int>(g_count);
  res.error_over_groups = !data.group.empty() && g_count >= 4;
  const std::size_t k_count = data.lag.size();
  const std::size_t k_hi = fdt_detail::upper_index(data.lag, o.window.t_max);
  const int h = o.window.local_half_width > 0 ? o.window.local_half_width
                                              : std::max(1, static_cast<int>((k_hi + 1) / 20));
  const auto first_positive =
      static_cast<std::size_t>(std::upper_bound(data.lag.begin(), data.lag.end(), 0.0) - data.lag.begin());
  const auto n_short = static_cast<std::size_t>(o.short_time_lags);
  if (first_positive + n_short > k_count)
    throw std::invalid_argument(fmt::format("fdt_options: short_time_lags = {}, accepted: <= {} (lags with t > 0)",
                                            n_short, k_count - first_positive));

  for (const auto& c : data.components) {
    fdt_component_result cr;
    cr.name = c.name;
    const auto m = fdt_detail::make_mean_curves(c);
    cr.chi_mean = row(m.chi, 0);
    cr.msd_mean = row(m.msd, 0);
    cr.chi_error = column_standard_errors(c.response);
    cr.msd_error = column_standard_errors(c.correlation);

    const auto local = fdt_detail::local_slopes(m, h, k_count - 1);
    cr.local_half_width = h;
    cr.local_slope = row(local, 0);
    cr.local_slope_error.assign(k_count, nan);
    for (std::size_t k = 0; k < k_count; ++k) {
      const auto kk = static_cast<Eigen::Index>(k);
      if (std::isnan(local(0, kk))) continue;
      std::vector<double> loo(static_cast<std::size_t>(r_count));
      for (Eigen::Index r = 0; r < r_count; ++r) loo[static_cast<std::size_t>(r)] = local(1 + r, kk);
      cr.local_slope_error[k] = jackknife_from_samples(local(0, kk), std::move(loo)).error;
    }

    // Group deletions (trajectories) only when groups are given and there are at least two.
    const bool grouped = !data.group.empty() && g_count >= 2;
    const auto mg = grouped ? fdt_detail::make_group_curves(c, data.group, g_count) : fdt_detail::mean_curves{};
    const auto& primary = res.error_over_groups ? mg : m;
    const double inv = 1.0 / o.einstein_factor;

    // The automatic window, and the headline window fixed in advance (fdt_analyzer.hpp).
    cr.automatic_window = fdt_detail::choose_window(data.lag, m, local, h, o.window);
    if (o.window.t_min) {
      cr.window = cr.automatic_window;
    } else {
      cr.window = fdt_detail::fixed_window(data.lag, o.window);
      cr.window.settled = cr.automatic_window.settled;
      cr.window.t_settle = cr.automatic_window.t_settle;
      cr.window.reference_slope = cr.automatic_window.reference_slope;
    }
    cr.long_time_fit = fit_rows(m, cr.window.first, cr.window.last);
    cr.slope = fdt_detail::window_slope(primary, cr.window.first, cr.window.last);
    cr.temperature = scaled(cr.slope, inv);
    cr.error_by_realisation =
        res.error_over_groups ? scaled(fdt_detail::window_slope(m, cr.window.first, cr.window.last), inv).error
                              : cr.temperature.error;
    cr.error_by_group = grouped ? scaled(fdt_detail::window_slope(mg, cr.window.first, cr.window.last), inv).error : nan;
    cr.automatic_temperature =
        scaled(fdt_detail::window_slope(primary, cr.automatic_window.first, cr.automatic_window.last), inv);
    cr.window_consistent =
        std::abs(cr.automatic_temperature.value - cr.temperature.value) <=
        2.0 * std::hypot(cr.automatic_temperature.error, cr.temperature.error);

    cr.short_first = first_positive;
    cr.short_last = first_positive + n_short - 1;
    cr.short_time_fit = fit_rows(m, cr.short_first, cr.short_last);
    cr.short_time_temperature = scaled(fdt_detail::window_slope(primary, cr.short_first, cr.short_last), inv);
    res.components.push_back(std::move(cr));
  }
  return res;
}

const fdt_component_result& fdt_result::component(std::string_view name) const {
  for (const auto& c : components)
    if (c.name == name) return c;
  std::vector<std::string> known;
  for (const auto& c : components) known.push_back(c.name);
  throw std::invalid_argument(
      fmt::format("fdt_result: unknown component '{}', accepted: {}", name, fmt::join(known, ", ")));
}

resampled_estimate fdt_result::temperature_ratio(std::string_view a, std::string_view b) const {
  return jackknife_ratio(component(a).temperature, component(b).temperature);
}

fdt_comparison compare_temperatures(const fdt_component_result& a, const fdt_component_result& b, double k_sigma) {
  return {compare(a.temperature.as_estimate(), b.temperature.as_estimate(), k_sigma),
          ratio(a.temperature.as_estimate(), b.temperature.as_estimate())};
}

}  // namespace edwards
