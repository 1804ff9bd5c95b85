#pragma once
// Internals of the fdt analysis (not installed), shared by run_fdt (fdt_results.cpp) and
// pool_fdt (fdt_pool.cpp): the same twin difference, the same /results layout.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/analysis/fdt_analyzer.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/fdt.hpp"

namespace edwards::fdt_detail {

// Names of an axis' observables: x keeps the names of a one-axis run; z adds "z" to the
// checkpoint key (".z") and to the raw series' prefix ("z_").
[[nodiscard]] inline std::string axis_key(int axis) { return axis == 0 ? std::string() : ".z"; }
[[nodiscard]] inline std::string axis_prefix(int axis) { return axis == 0 ? std::string() : "z_"; }

// The name prefix of trajectory k's raw series: "" for k = 0 (a single run's names), "t<k>_".
[[nodiscard]] std::string trajectory_prefix(std::size_t k);

// Twin runs: every component's response becomes chi_p - beta(t) chi_u, chi_u = unperturbed[s]
// (R x K, the rows of `data`); beta = 1, or with control_variate the variance-minimising weight
// in [0, 1] per lag over all rows of `data` (fdt_results.cpp).
void subtract_twin(fdt_data& data, const std::vector<Eigen::MatrixXd>& unperturbed, bool control_variate);

// The component of a species along axis `axis` of `n_axes`: the species' name with one axis,
// "<species>_x" / "<species>_z" with two (fdt_force_result).
[[nodiscard]] std::string component_name(const std::string& species, int axis, std::size_t n_axes);
// With two or more axes (components ordered axis-major, as component_name's), puts in front one
// component per species whose rows are the mean over the axes of B and of chi: the headline.
void prepend_axis_means(fdt_data& data, const std::vector<std::string>& species, std::size_t n_axes);

// Force j's results: the pooled series f<j>_*, the attributes of /results/f<j> and its
// species, and the table of the analyses alone (f<j>_fdt_trajectories; with runs, f<j>_fdt_runs).
void write_force_result(io::trajectory_writer& w, std::size_t j, const fdt_force_result& fr,
                        const std::vector<std::string>& species);
// The background means of `sum` (energy, pressure, T_kin) and the force ratios under /results.
void write_background(io::trajectory_writer& w, const fdt_summary& sum);

}  // namespace edwards::fdt_detail
