#pragma once
// Internals shared by the fdt_analyzer sources (not installed).
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "edwards/analysis/fdt_analyzer.hpp"

namespace edwards::fdt_detail {

using row_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Mean curves over all realisations (row 0) and over all but realisation r (row 1 + r): every
// jackknife quantity is then a function of one row.
struct mean_curves {
  row_matrix chi, msd;  // (R + 1) x K
  [[nodiscard]] Eigen::Index realisations() const { return chi.rows() - 1; }
};
[[nodiscard]] mean_curves make_mean_curves(const fdt_component_data& c);
// The same with one group of realisations deleted per row: row 1 + g = mean over the
// realisations whose group is not g (group validated: size R, values in [0, groups), none empty).
[[nodiscard]] mean_curves make_group_curves(const fdt_component_data& c, const std::vector<std::size_t>& group,
                                            std::size_t groups);

// Index of the last lag <= t_max (the last lag when not given).
[[nodiscard]] std::size_t upper_index(const std::vector<double>& lag, const std::optional<double>& t_max);

// Least-squares slope of y on x over n points; NaN when all x are equal.
[[nodiscard]] double slope(const double* x, const double* y, std::size_t n);

// Slope of msd on chi over lags [first, last] for the full set and each deletion.
[[nodiscard]] resampled_estimate window_slope(const mean_curves& m, std::size_t first, std::size_t last);

// Local slopes over lags [k - h, k + h]: row 0 full, rows 1..R deletions; NaN where the block
// does not fit in [0, k_hi].
[[nodiscard]] row_matrix local_slopes(const mean_curves& m, int h, std::size_t k_hi);

// The fixed late window [min_fraction t_hi, t_hi] (not automatic; no settle test).
[[nodiscard]] fdt_window fixed_window(const std::vector<double>& lag, const fdt_window_options& o);

// The window rule documented in fdt_analyzer.hpp.
[[nodiscard]] fdt_window choose_window(const std::vector<double>& lag, const mean_curves& m,
                                       const row_matrix& local, int h, const fdt_window_options& o);

}  // namespace edwards::fdt_detail
