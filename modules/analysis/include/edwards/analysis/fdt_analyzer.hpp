#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "edwards/analysis/statistics.hpp"
#include "edwards/core/series.hpp"

namespace edwards {

// Fluctuation-dissipation analyzer: the "Einstein" (dynamic) temperature from the parametric
// plot of a correlation B(t) (mean-square displacement) against an integrated response chi(t).
//
// Input, per component (species, or any group): R realisations (time origins t_w), each with
// B_r(t_k) and chi_r(t_k) on a common grid of lags t_k = t - t_w. All components share the same
// realisations (measured in the same runs), which is what lets ratios between components use
// the same jackknife deletions.
//
// Twin-run response: chi may also be the difference between a perturbed and an unperturbed run
// started from the same state with the same noise, chi_r = <eps_i (x_i^pert - x_i^unpert)> / f.
// The analyzer does not care: the caller passes that difference as chi. (It removes the
// zero-mean noise term of the direct estimator <eps_i x_i> / f, so far fewer realisations are needed.)
//
// Output, per component:
//  - the parametric curve: mean chi(t_k), mean B(t_k) and their standard errors over realisations;
//  - the local slope dB/dchi(t_k): least-squares slope of the mean curves over the 2h+1 lags
//    centred on t_k (NaN where the block does not fit), with its jackknife error;
//  - the long-time slope s = dB/dchi: least-squares fit B = a + s chi of the mean curves over a
//    window of lags, T_eff = s / einstein_factor (default 2, the 1-D Einstein relation
//    B = 2 T chi). The error is a delete-one jackknife over realisations: each sample refits the
//    slope, on the same window, to the mean curves of the other R - 1 realisations. (The fit's own
//    errors are not used: successive lags of one realisation are strongly correlated.)
//  - the short-time temperature, fitted the same way on the first `short_time_lags` lags with
//    t > 0 (the ballistic / rattling regime), for contrast with T_eff (and with T_kin).
//
// Window rule (automatic unless t_min is given). Let t_hi = t_max option or the last lag.
//  1. Reference slope s_ref: the fit over the last reference_fraction of [0, t_hi], i.e. lags in
//     [(1 - reference_fraction) t_hi, t_hi] (at least the last two lags). This part of the curve
//     is taken as asymptotic; a run too short for that is reported as settled = false.
//  2. The local slope s_k "has settled" at lag t_k when
//        |s_k - s_ref| <= max(settle_tolerance |s_ref|, settle_sigmas * sigma_k),
//     sigma_k the jackknife error of s_k - s_ref (so pure noise does not count as unsettled).
//  3. t_settle = the earliest lag from which every local slope up to the start of the reference
//     window has settled. If even the last one has not, settled = false and t_settle = start of
//     the reference window.
//  4. t_start = max(min_fraction * t_hi, t_settle); the window is all lags in [t_start, t_hi].
//     min_fraction (default 1/2) keeps the fit in the long-time regime even when the transient
//     looks settled early; the settle test moves t_start later when the transient (ballistic
//     motion, cage rattling) lasts beyond min_fraction * t_hi.
// Explicit t_min (and/or t_max) override this: the window is then all lags in [t_min, t_hi].
//
// Which window gives the headline T_eff (the rule that keeps the sign from flipping on noise).
// The automatic window is data-dependent: when the local slopes are noisy the settle test fails
// somewhere and the window shrinks to the reference window (the last quarter), where chi has the
// smallest range and the largest noise, so the slope of a ratio with a noisy denominator takes
// either sign. Therefore:
//  - the headline `temperature` is fitted over a window fixed before looking at the data: the
//    late window [min_fraction t_hi, t_hi] (default: the last half of the lags), or the explicit
//    [t_min, t_hi] when t_min is given;
//  - the automatic window's estimate is reported beside it (`automatic_temperature`) as a test
//    of straightness: `window_consistent` is false when the two differ by more than 2 combined
//    errors, i.e. the curve is not yet straight over the last half (lengthen the windows).
//
// Errors: realisations may carry a group (fdt_data::group, e.g. the independent trajectory each
// time origin was taken from). The jackknife is then done twice, deleting one realisation and
// deleting one group; the headline error is the group jackknife when there are >= 4 groups (it
// also covers correlations between origins of one trajectory), else the realisation jackknife.
// Both are reported.
struct fdt_window_options {
  std::optional<double> t_min;
  std::optional<double> t_max;
  double min_fraction = 0.5;         // [0, 1)
  double reference_fraction = 0.25;  // (0, 1]
  double settle_tolerance = 0.05;    // > 0, relative
  double settle_sigmas = 3.0;        // >= 0; 3 so that noise alone flags a lag in ~0.3 % of cases
  int local_half_width = 0;          // h in lags; 0 = max(1, (number of lags up to t_hi) / 20)
};

struct fdt_options {
  double einstein_factor = 2.0;  // > 0: T = slope / einstein_factor
  fdt_window_options window;
  int short_time_lags = 3;  // >= 2 lags with t > 0
};

struct fdt_component_data {
  std::string name;
  Eigen::MatrixXd correlation;  // R x K: B_r(t_k), e.g. mean-square displacement along x
  Eigen::MatrixXd response;     // R x K: chi_r(t_k), integrated response (or twin-run difference)
};

struct fdt_data {
  std::vector<double> lag;  // K lags, finite, >= 0, strictly increasing
  std::vector<fdt_component_data> components;
  // Per realisation: its group (0, 1, ..., G - 1, every group non-empty), e.g. its trajectory.
  // Empty: every realisation is its own group.
  std::vector<std::size_t> group;

  // From one correlation and one response series per realisation, each with one column per
  // component (same names, same order) and the same number of samples. lag_k = time_k - origin_r
  // when origin times are given (one per realisation), else time_k itself. All realisations must
  // have the same lags (to 1e-9 of the largest lag).
  [[nodiscard]] static fdt_data from_series(const std::vector<series>& correlation,
                                            const std::vector<series>& response,
                                            std::span<const double> origin_times = {});
};

struct fdt_window {
  std::size_t first = 0, last = 0;  // lag indices, inclusive
  double t_min = 0.0, t_max = 0.0;  // lag[first], lag[last]
  bool automatic = true;
  bool settled = true;              // automatic only: the local slope settled before the reference window
  double t_settle = 0.0;            // automatic only
  double reference_slope = 0.0;     // automatic only: s_ref
};

struct fdt_component_result {
  std::string name;
  std::vector<double> chi_mean, chi_error, msd_mean, msd_error;  // per lag; errors = standard errors
  std::vector<double> local_slope, local_slope_error;            // per lag; NaN outside [h, K-1-h]
  int local_half_width = 0;

  fdt_window window;               // the headline window: fixed late window, or explicit
  line_fit long_time_fit;          // of the mean curves on the window (use slope.error, not its errors)
  resampled_estimate slope;        // dB/dchi on the window, headline jackknife
  resampled_estimate temperature;  // slope / einstein_factor; samples = delete-one values (headline jackknife)
  double error_by_realisation = 0.0;  // the error of `temperature` by deleting one realisation
  double error_by_group = 0.0;        // ... by deleting one group (NaN with fewer than 2 groups)

  fdt_window automatic_window;               // the data-dependent rule above (= window when t_min is given)
  resampled_estimate automatic_temperature;  // on automatic_window, headline jackknife
  bool window_consistent = true;             // |T_auto - T| <= 2 sqrt(err_auto^2 + err^2)

  std::size_t short_first = 0, short_last = 0;  // lag indices of the short-time fit, inclusive
  line_fit short_time_fit;
  resampled_estimate short_time_temperature;
};

// Two temperatures compared: difference with z-score and agreement flag, and their ratio.
struct fdt_comparison {
  comparison difference;
  estimate ratio;
};

struct fdt_result {
  std::vector<double> lag;
  int realisations = 0;
  int groups = 0;                    // distinct groups (= realisations when fdt_data::group is empty)
  bool error_over_groups = false;    // the headline errors delete one group (groups >= 4)
  double einstein_factor = 2.0;
  std::vector<fdt_component_result> components;

  // Throws std::invalid_argument for an unknown name (listing the known ones).
  [[nodiscard]] const fdt_component_result& component(std::string_view name) const;
  // T_a / T_b with a jackknife error from the same deletions (components share realisations).
  [[nodiscard]] resampled_estimate temperature_ratio(std::string_view a, std::string_view b) const;

  // For the HDF5 writer, per component c:
  //   "fdt_curve_<c>": time = lag, step = lag index, columns chi, chi_error, msd, msd_error,
  //                    local_slope, local_slope_error;
  //   "fdt_temperature_<c>": one row (step 0, time 0), columns T_eff, T_eff_error, T_eff_bias,
  //                    slope, slope_error, intercept, t_min, t_max, settled (0/1), t_settle,
  //                    T_short, T_short_error, T_auto, T_auto_error, t_min_auto, window_consistent,
  //                    T_eff_error_realisations, T_eff_error_groups;
  // and "fdt_jackknife": one row per deletion r of the headline jackknife (a realisation or a
  // group; step = time = r), columns
  //   T_eff/<c> and T_short/<c>, so ratios can be recomputed from the file.
  [[nodiscard]] std::vector<series> to_series() const;
  // A human-readable table: per component T_eff, T_short, window, and all pairwise ratios.
  [[nodiscard]] std::string summary_table() const;
};

class fdt_analyzer {
 public:
  explicit fdt_analyzer(fdt_options options = {});  // validates the options
  [[nodiscard]] const fdt_options& options() const { return options_; }
  // Throws std::invalid_argument for inconsistent data (shapes, lags, R < 2, non-finite values)
  // or a window with fewer than two lags.
  [[nodiscard]] fdt_result analyze(const fdt_data& data) const;

 private:
  fdt_options options_;
};

// Compares the temperatures of two independent analyses (e.g. two forcing amplitudes f, or two
// protocols): errors add in quadrature; agree when |z| <= k_sigma.
[[nodiscard]] fdt_comparison compare_temperatures(const fdt_component_result& a, const fdt_component_result& b,
                                                  double k_sigma = 2.0);

}  // namespace edwards
