#include <fmt/format.h>

#include "edwards/analysis/fdt_analyzer.hpp"

namespace edwards {

std::vector<series> fdt_result::to_series() const {
  std::vector<series> out;
  const auto k_count = static_cast<Eigen::Index>(lag.size());
  for (const auto& c : components) {
    series curve;
    curve.name = "fdt_curve_" + c.name;
    curve.description = fmt::format(
        "parametric FDT curve of '{}': means over {} realisations of chi (integrated response) and msd (B), "
        "standard errors, local slope dB/dchi over {} lags; time = lag since the origin, step = lag index",
        c.name, realisations, 2 * c.local_half_width + 1);
    curve.columns = {"chi", "chi_error", "msd", "msd_error", "local_slope", "local_slope_error"};
    curve.values.resize(k_count, 6);
    for (Eigen::Index k = 0; k < k_count; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      curve.step.push_back(k);
      curve.time.push_back(lag[kk]);
      curve.values.row(k) << c.chi_mean[kk], c.chi_error[kk], c.msd_mean[kk], c.msd_error[kk], c.local_slope[kk],
          c.local_slope_error[kk];
    }
    out.push_back(std::move(curve));

    series t;
    t.name = "fdt_temperature_" + c.name;
    t.description = fmt::format(
        "Einstein temperature of '{}': T_eff = slope / {} of B vs chi on lags [t_min, t_max] (jackknife over {} "
        "realisations); T_short on lags {}..{}",
        c.name, einstein_factor, realisations, c.short_first, c.short_last);
    t.columns = {"T_eff", "T_eff_error", "T_eff_bias", "slope", "slope_error", "intercept", "t_min", "t_max",
                 "settled", "t_settle", "T_short", "T_short_error", "T_auto", "T_auto_error", "t_min_auto",
                 "window_consistent", "T_eff_error_realisations", "T_eff_error_groups"};
    Eigen::RowVectorXd v(18);
    v << c.temperature.value, c.temperature.error, c.temperature.bias, c.slope.value, c.slope.error,
        c.long_time_fit.intercept, c.window.t_min, c.window.t_max, c.window.settled ? 1.0 : 0.0, c.window.t_settle,
        c.short_time_temperature.value, c.short_time_temperature.error, c.automatic_temperature.value,
        c.automatic_temperature.error, c.automatic_window.t_min, c.window_consistent ? 1.0 : 0.0,
        c.error_by_realisation, c.error_by_group;
    t.append(0, 0.0, v);
    out.push_back(std::move(t));
  }

  series jk;
  jk.name = "fdt_jackknife";
  jk.description = error_over_groups ? "delete-one jackknife temperatures: row r = group (trajectory) r left out"
                                      : "delete-one jackknife temperatures: row r = realisation r left out";
  for (const auto& c : components) {
    jk.columns.push_back("T_eff/" + c.name);
    jk.columns.push_back("T_short/" + c.name);
  }
  const int deletions = components.empty() ? 0 : static_cast<int>(components.front().temperature.samples.size());
  for (int r = 0; r < deletions; ++r) {
    Eigen::RowVectorXd v(static_cast<Eigen::Index>(jk.columns.size()));
    Eigen::Index j = 0;
    for (const auto& c : components) {
      v(j++) = c.temperature.samples[static_cast<std::size_t>(r)];
      v(j++) = c.short_time_temperature.samples[static_cast<std::size_t>(r)];
    }
    jk.append(r, static_cast<double>(r), v);
  }
  out.push_back(std::move(jk));
  return out;
}

std::string fdt_result::summary_table() const {
  std::string s = fmt::format(
      "FDT analysis: {} realisations in {} groups, {} lags in [{:.4g}, {:.4g}], B = {} T chi; errors: jackknife over "
      "{}\n",
      realisations, groups, lag.size(), lag.front(), lag.back(), einstein_factor,
      error_over_groups ? "groups (as the caller grouped the realisations)" : "realisations");
  s += fmt::format("{:<12} {:>12} {:>10} {:>23} {:>12} {:>10} {:>11} {:>8} {:>12} {:>10}\n", "component", "T_eff",
                   "+-", "window [t_min, t_max]", "T_auto", "+-", "auto t_min", "settled", "T_short", "+-");
  for (const auto& c : components)
    s += fmt::format("{:<12} {:>12.5g} {:>10.2g} {:>11.4g} {:>11.4g} {:>12.5g} {:>10.2g} {:>11.4g} {:>8} {:>12.5g} "
                     "{:>10.2g}{}\n",
                     c.name, c.temperature.value, c.temperature.error, c.window.t_min, c.window.t_max,
                     c.automatic_temperature.value, c.automatic_temperature.error, c.automatic_window.t_min,
                     !c.automatic_window.automatic ? "manual" : (c.automatic_window.settled ? "yes" : "NO"),
                     c.short_time_temperature.value, c.short_time_temperature.error,
                     c.window_consistent ? "" : "  (automatic and fixed windows differ by > 2 sigma)");
  if (components.size() > 1) {
    s += "ratios (jackknife with shared deletions):\n";
    for (std::size_t a = 0; a < components.size(); ++a)
      for (std::size_t b = a + 1; b < components.size(); ++b) {
        const auto r = temperature_ratio(components[a].name, components[b].name);
        s += fmt::format("  T_{} / T_{} = {:.5g} +- {:.2g}\n", components[a].name, components[b].name, r.value,
                         r.error);
      }
  }
  return s;
}

}  // namespace edwards
