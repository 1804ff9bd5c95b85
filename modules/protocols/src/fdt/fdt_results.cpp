// run_fdt's results: the raw series of every trajectory, the pooled analysis per force, each
// trajectory alone (for the error test), the background means and the isotropy test, into the
// file's /results (the summary, as JSON and as text: fdt_summary.cpp). Main thread only (HDF5).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/core.h>

#include "edwards/core/units.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/series_tools.hpp"
#include "fdt_analysis.hpp"
#include "fdt_trajectory.hpp"

namespace edwards {

namespace fdt_detail {

std::string trajectory_prefix(std::size_t k) { return k == 0 ? std::string() : fmt::format("t{}_", k); }

// Twins: chi = chi_perturbed - beta(t) chi_unperturbed. beta = 1 is the plain twin
// difference; with control_variate, beta(t) = cov(chi_p, chi_u) / var(chi_u) over the
// realisations, clipped to [0, 1], the variance-minimising weight of a control variate whose
// mean is zero (the unforced grains' <eps x> has mean zero). While the twins are correlated
// beta ~ 1; once chaos has decorrelated them beta -> 0 and chi tends to the direct estimator,
// whose noise sqrt(B / N_s) / f is sqrt(2) below the twin difference's. beta is taken from all
// realisations of `data` (not re-estimated per jackknife deletion): a bias O(1 / R), far below
// the errors.
void subtract_twin(fdt_data& data, const std::vector<Eigen::MatrixXd>& unperturbed, bool control_variate) {
  const auto cols = static_cast<Eigen::Index>(data.lag.size());
  for (std::size_t s = 0; s < data.components.size(); ++s) {
    auto& chi_p = data.components[s].response;
    const auto& chi_u = unperturbed.at(s);
    for (Eigen::Index k = 0; k < cols; ++k) {
      double beta = 1.0;
      if (control_variate && chi_p.rows() >= 2) {
        const Eigen::ArrayXd a = chi_p.col(k).array() - chi_p.col(k).mean();
        const Eigen::ArrayXd b = chi_u.col(k).array() - chi_u.col(k).mean();
        const double var = (b * b).sum();
        beta = var > 0.0 ? std::clamp((a * b).sum() / var, 0.0, 1.0) : 1.0;
      }
      chi_p.col(k) -= beta * chi_u.col(k);
    }
  }
}

std::string component_name(const std::string& species, int axis, std::size_t n_axes) {
  return n_axes == 1 ? species : species + "_" + axes_name({axis});
}

void prepend_axis_means(fdt_data& data, const std::vector<std::string>& species, std::size_t n_axes) {
  if (n_axes < 2) return;
  std::vector<fdt_component_data> means;
  for (std::size_t s = 0; s < species.size(); ++s) {
    const auto& x = data.components.at(s);
    fdt_component_data c{species[s], Eigen::MatrixXd::Zero(x.correlation.rows(), x.correlation.cols()),
                         Eigen::MatrixXd::Zero(x.response.rows(), x.response.cols())};
    for (std::size_t a = 0; a < n_axes; ++a) {
      const auto& one = data.components.at(a * species.size() + s);
      c.correlation += one.correlation / static_cast<double>(n_axes);
      c.response += one.response / static_cast<double>(n_axes);
    }
    means.push_back(std::move(c));
  }
  data.components.insert(data.components.begin(), means.begin(), means.end());
}

namespace {

// The analysis input of force j from the trajectories listed, every origin of theirs that is
// complete; realisations grouped by their position in `which`. Twins take B from the
// unperturbed run and chi = perturbed - unperturbed. One component per species and axis
// ("<species>_x", "<species>_z" with two axes, the species' name with one); with two axes the
// species' own components come first: per realisation, the mean of the axes' B and of their chi
// (after the twin difference), so that the one-axis analyses beside them use the same deletions.
fdt_data force_data(const std::vector<fdt_measurements>& m, const std::vector<std::size_t>& which, std::size_t j,
                    const fdt_parameters& p, const std::vector<std::string>& species) {
  const std::size_t n_axes = p.axes.size();
  const auto correlation_of = [&](const fdt_observables& ob, std::size_t a) -> const std::vector<series>& {
    return p.twin ? ob.twin_msd[a].per_origin() : ob.channels[j].axes[a].displacement.per_origin();
  };
  Eigen::Index cols = -1, rows = 0;
  for (const auto t : which) {
    const auto& ob = *m[t].observables;
    for (std::size_t k = 0; k < m[t].completed; ++k, ++rows)
      for (std::size_t a = 0; a < n_axes; ++a) {
        const Eigen::Index c = std::min(ob.channels[j].axes[a].perturbed.per_origin()[k].samples(),
                                        correlation_of(ob, a)[k].samples());
        cols = cols < 0 ? c : std::min(cols, c);
      }
  }
  fdt_data data;
  const auto& first = m[which.front()].observables->channels[j].axes.front().perturbed.per_origin().front();
  data.lag.assign(first.time.begin(), first.time.begin() + cols);
  for (std::size_t a = 0; a < n_axes; ++a)
    for (std::size_t s = 0; s < species.size(); ++s)
      data.components.push_back(
          {component_name(species[s], p.axes[a], n_axes), Eigen::MatrixXd(rows, cols), Eigen::MatrixXd(rows, cols)});
  std::vector<Eigen::MatrixXd> unperturbed;  // per component, R x K: chi of the unforced twin
  if (p.twin)
    for (std::size_t c = 0; c < data.components.size(); ++c) unperturbed.emplace_back(rows, cols);
  Eigen::Index r = 0;
  for (std::size_t g = 0; g < which.size(); ++g) {
    const auto& ob = *m[which[g]].observables;
    for (std::size_t k = 0; k < m[which[g]].completed; ++k, ++r) {
      for (std::size_t a = 0; a < n_axes; ++a) {
        const auto& c = ob.channels[j].axes[a];
        const auto& b = correlation_of(ob, a);
        for (std::size_t s = 0; s < species.size(); ++s) {
          const auto col = static_cast<Eigen::Index>(s);
          const std::size_t index = a * species.size() + s;
          auto& comp = data.components[index];
          comp.correlation.row(r) = b[k].values.col(col).head(cols).transpose();
          comp.response.row(r) = c.perturbed.per_origin()[k].values.col(col).head(cols).transpose();
          if (p.twin) unperturbed[index].row(r) = c.unperturbed.per_origin()[k].values.col(col).head(cols).transpose();
        }
      }
      data.group.push_back(g);
    }
  }
  if (p.twin) subtract_twin(data, unperturbed, p.control_variate);
  prepend_axis_means(data, species, n_axes);
  return data;
}

// Mean, sd and the error of the mean over every sample of one column of a background series,
// all trajectories. The error is by batch means (samples along a trajectory are correlated):
// each trajectory's samples in `batches_per_trajectory` consecutive blocks, the error the
// scatter of all block means / sqrt(their number). NaN with fewer than 2 blocks.
struct pooled {
  double mean = 0.0, sd = 0.0, error = std::numeric_limits<double>::quiet_NaN();
};

pooled pooled_mean(const std::vector<fdt_measurements>& m, const std::string& name, const std::string& column_name,
                   Eigen::Index column = -1) {
  constexpr std::size_t batches_per_trajectory = 10;
  std::vector<double> v, blocks;
  for (const auto& t : m) {
    const auto bg = t.observables->background.result();
    const auto& s = find_series(bg, name);
    const Eigen::Index c = column >= 0 ? column : column_index(s, column_name);
    const auto n = static_cast<std::size_t>(s.samples());
    for (Eigen::Index i = 0; i < s.samples(); ++i) v.push_back(s.values(i, c));
    const std::size_t size = n / batches_per_trajectory;
    for (std::size_t b = 0; size > 0 && b < batches_per_trajectory; ++b)
      blocks.push_back(s.values.col(c).segment(static_cast<Eigen::Index>(b * size), static_cast<Eigen::Index>(size)).mean());
  }
  pooled r;
  if (v.empty()) return r;
  const auto mean_sd = [](const std::vector<double>& x) {
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
    double ss = 0.0;
    for (const double y : x) ss += (y - mean) * (y - mean);
    return std::pair{mean, x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0};
  };
  std::tie(r.mean, r.sd) = mean_sd(v);
  if (blocks.size() >= 2) r.error = mean_sd(blocks).second / std::sqrt(static_cast<double>(blocks.size()));
  return r;
}

}  // namespace

void write_raw_series(const std::vector<fdt_measurements>& m, io::trajectory_writer& w, const fdt_parameters& p) {
  for (std::size_t t = 0; t < m.size(); ++t) {
    const auto& ob = *m[t].observables;
    const auto pre = trajectory_prefix(t);
    // The background is sampled along the run: a time series. B and chi are functions of the lag
    // since an origin: results (trajectory_writer.hpp, write_result_series).
    for (const auto& s : ob.background.result()) w.write_series(renamed(s, pre));
    for (std::size_t j = 0; j < ob.channels.size(); ++j)
      for (const auto& c : ob.channels[j].axes) {
        const std::string prefix = pre + fmt::format("f{}_", j) + axis_prefix(c.axis);
        for (auto s : c.displacement.result()) w.write_result_series(renamed(std::move(s), prefix));
        for (auto s : c.perturbed.result()) w.write_result_series(renamed(std::move(s), prefix));
        if (p.twin)
          for (auto s : c.unperturbed.result()) w.write_result_series(renamed(std::move(s), prefix + "unperturbed_"));
      }
    if (p.twin)
      for (const auto& twin : ob.twin_msd)
        for (auto s : twin.result()) w.write_result_series(renamed(std::move(s), pre + "twin_" + axis_prefix(twin.axis())));
  }
}

namespace {

// One table of analyses alone (trajectories or runs): T_eff (fixed window), its error and T_auto
// per species, one row each.
series alone_table(const std::string& name, const std::string& what, const fdt_force_result& fr,
                   const std::vector<fdt_result>& alone) {
  series ts;
  ts.name = name;
  ts.description = "each " + what + " analysed alone: T_eff (fixed window) and its jackknife error over that " + what +
                   "'s origins; step = " + what + " index";
  for (const auto& comp : fr.fdt.components)
    for (const auto* col : {"T_eff/", "T_eff_error/", "T_auto/"}) ts.columns.push_back(col + comp.name);
  for (std::size_t t = 0; t < alone.size(); ++t) {
    Eigen::RowVectorXd v(static_cast<Eigen::Index>(ts.columns.size()));
    Eigen::Index i = 0;
    for (const auto& comp : alone[t].components) {
      v(i++) = comp.temperature.value;
      v(i++) = comp.temperature.error;
      v(i++) = comp.automatic_temperature.value;
    }
    ts.append(static_cast<std::int64_t>(t), static_cast<double>(t), v);
  }
  return ts;
}

}  // namespace

void write_force_result(io::trajectory_writer& w, std::size_t j, const fdt_force_result& fr,
                        const std::vector<std::string>& species) {
  const unit_system paper = unit_system::paper();
  const auto to_paper = [&](double v) { return unit_system::convert(v, "temperature", unit_system{}, paper); };
  const auto group0 = fmt::format("/results/f{}", j);
  for (auto s : fr.fdt.to_series()) w.write_result_series(renamed(std::move(s), fmt::format("f{}_", j)));
  for (std::size_t c = 0; c < fr.fdt.components.size(); ++c) {
    const auto& comp = fr.fdt.components[c];
    const auto group = group0 + "/" + comp.name;
    w.set_attribute(group, "force", fr.force);
    w.set_attribute(group, "T_dyn", comp.temperature.value);
    w.set_attribute(group, "T_dyn_error", comp.temperature.error);
    w.set_attribute(group, "T_dyn_error_origins", comp.error_by_realisation);
    // error_by_group deletes one of the analysis' groups: runs when they are the groups
    // (fdt_force_result), trajectories otherwise; each under its own name.
    w.set_attribute(group, "T_dyn_error_trajectories",
                    fr.by_trajectory ? fr.by_trajectory->components[c].error_by_group : comp.error_by_group);
    if (fr.groups_are_runs()) w.set_attribute(group, "T_dyn_error_runs", comp.error_by_group);
    w.set_attribute(group, "T_dyn_paper", to_paper(comp.temperature.value));
    w.set_attribute(group, "T_dyn_error_paper", to_paper(comp.temperature.error));
    w.set_attribute(group, "T_dyn_auto", comp.automatic_temperature.value);
    w.set_attribute(group, "T_dyn_auto_error", comp.automatic_temperature.error);
    w.set_attribute(group, "T_dyn_auto_t_min", comp.automatic_window.t_min);
    w.set_attribute(group, "t_min", comp.window.t_min);
    w.set_attribute(group, "t_max", comp.window.t_max);
    w.set_attribute(group, "window_consistent", static_cast<std::int64_t>(comp.window_consistent));
    const auto put_scatter = [&](const std::string& prefix, const std::vector<fdt_result>& alone) {
      if (alone.empty()) return;
      const auto sc = scatter_of(alone, c);
      w.set_attribute(group, prefix + "_count", static_cast<std::int64_t>(sc.count));
      w.set_attribute(group, prefix + "_scatter", sc.scatter);
      w.set_attribute(group, prefix + "_error_rms", sc.rms_error);
    };
    put_scatter("trajectory", fr.trajectories);
    put_scatter("run", fr.runs);
  }
  w.set_attribute(group0, "force", fr.force);
  w.set_attribute(group0, "force_paper", unit_system::convert(fr.force, "force", unit_system{}, paper));
  w.set_attribute(group0, "realisations", static_cast<std::int64_t>(fr.fdt.realisations));
  const int trajectories = fr.by_trajectory ? fr.by_trajectory->groups : fr.fdt.groups;
  w.set_attribute(group0, "trajectories", static_cast<std::int64_t>(trajectories));
  // pool_fdt: the runs pooled at this force (the groups when there are 4 or more).
  if (fr.pooled_runs > 0) w.set_attribute(group0, "runs", static_cast<std::int64_t>(fr.pooled_runs));
  w.set_attribute(group0, "error_over_trajectories",
                  static_cast<std::int64_t>(fr.fdt.error_over_groups && !fr.groups_are_runs()));
  w.set_attribute(group0, "error_over_runs", static_cast<std::int64_t>(fr.fdt.error_over_groups && fr.groups_are_runs()));
  if (fr.fdt.components.size() >= 2) {
    const auto& a = fr.fdt.components[0];
    const auto& b = fr.fdt.components[1];
    const auto r = fr.fdt.temperature_ratio(a.name, b.name);
    w.set_attribute(group0, "species_ratio", r.value);
    w.set_attribute(group0, "species_ratio_error", r.error);
    const auto ra = jackknife_ratio(a.automatic_temperature, b.automatic_temperature);
    w.set_attribute(group0, "species_ratio_auto", ra.value);
    w.set_attribute(group0, "species_ratio_auto_error", ra.error);
    if (fr.by_trajectory)
      w.set_attribute(group0, "species_ratio_error_trajectories",
                      fr.by_trajectory->temperature_ratio(a.name, b.name).error);
  }
  const auto axes = analyse_axes(fr, species);
  for (const auto& [axis, r] : axes.species_ratio) {
    w.set_attribute(group0, "species_ratio_" + axis, r.value);
    w.set_attribute(group0, "species_ratio_" + axis + "_error", r.error);
  }
  for (const auto& c : axes.isotropy) {
    const auto group = group0 + "/isotropy/" + c.species;
    w.set_attribute(group, "T_z_over_T_x", c.ratio);
    w.set_attribute(group, "T_z_over_T_x_error", c.ratio_error);
    w.set_attribute(group, "z", c.z);
  }
  if (!fr.trajectories.empty())
    w.write_result_series(alone_table(fmt::format("f{}_fdt_trajectories", j), "trajectory", fr, fr.trajectories));
  if (!fr.runs.empty()) w.write_result_series(alone_table(fmt::format("f{}_fdt_runs", j), "run", fr, fr.runs));
}

void write_background(io::trajectory_writer& w, const fdt_summary& sum) {
  const unit_system paper = unit_system::paper();
  const auto to_paper = [&](double v) { return unit_system::convert(v, "temperature", unit_system{}, paper); };
  for (std::size_t a = 0; a + 1 < sum.per_force.size(); ++a)
    for (const auto& comp : sum.per_force[a].fdt.components) {
      const auto cmp = compare_temperatures(comp, sum.per_force[a + 1].fdt.component(comp.name));
      const auto group = fmt::format("/results/force_ratio_f{}_f{}/{}", a, a + 1, comp.name);
      w.set_attribute(group, "ratio", cmp.ratio.value);
      w.set_attribute(group, "ratio_error", cmp.ratio.error);
      w.set_attribute(group, "z", cmp.difference.z);
    }
  for (std::size_t sp = 0; sp < sum.species.size() && sp < sum.kinetic_temperature_x.size(); ++sp) {
    w.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_x", sum.kinetic_temperature_x[sp]);
    w.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_x_error", sum.kinetic_temperature_x_error[sp]);
    w.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_3d", sum.kinetic_temperature_3d[sp]);
    w.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_x_paper", to_paper(sum.kinetic_temperature_x[sp]));
  }
  w.set_attribute("/results", "energy_mean", sum.energy_mean);
  w.set_attribute("/results", "energy_sd", sum.energy_sd);
  w.set_attribute("/results", "energy_mean_error", sum.energy_error);
  w.set_attribute("/results", "energy_mean_paper", unit_system::convert(sum.energy_mean, "energy", unit_system{}, paper));
  w.set_attribute("/results", "pressure", sum.pressure);
  w.set_attribute("/results", "pressure_error", sum.pressure_error);
  w.set_attribute("/results", "interrupted", static_cast<std::int64_t>(sum.interrupted));
  w.set_attribute("/results", "trajectories", static_cast<std::int64_t>(sum.trajectories));
  w.set_attribute("/results", "units", std::string("reduced: G = 1, rho = 1, R_u = R1 = 0.105 mm; *_paper: R_u = R1 + R2 = 0.18 mm"));
}

void analyse_and_write(const std::vector<fdt_measurements>& m, const fdt_parameters& p, io::trajectory_writer& w,
                       fdt_summary& sum) {
  std::size_t completed = 0;
  std::vector<std::size_t> used;
  for (std::size_t t = 0; t < m.size(); ++t) {
    completed += m[t].completed;
    if (m[t].completed > 0) used.push_back(t);
  }
  // The analysis takes complete origins only: an interrupted window has fewer lags than the others.
  if (completed >= 2) {
    const fdt_analyzer analyzer(p.analysis);
    for (std::size_t j = 0; j < p.forces.size(); ++j) {
      fdt_force_result fr{p.forces[j], analyzer.analyze(force_data(m, used, j, p, sum.species)), {}, {}, std::nullopt};
      if (m.size() >= 2)
        for (const auto t : used)
          if (m[t].completed >= 2) fr.trajectories.push_back(analyzer.analyze(force_data(m, {t}, j, p, sum.species)));
      write_force_result(w, j, fr, sum.species);
      sum.per_force.push_back(std::move(fr));
    }
  }
  const auto n_species = static_cast<Eigen::Index>(sum.species.size());
  for (Eigen::Index s = 0; s < n_species; ++s) {
    const auto tx = pooled_mean(m, "kinetic_temperature_x", "", s);
    sum.kinetic_temperature_x.push_back(tx.mean);
    sum.kinetic_temperature_x_error.push_back(tx.error);
    sum.kinetic_temperature_3d.push_back(pooled_mean(m, "kinetic_temperature_3d", "", s).mean);
  }
  const auto en = pooled_mean(m, "energy", "E");
  sum.energy_mean = en.mean;
  sum.energy_sd = en.sd;
  sum.energy_error = en.error;
  const auto pr = pooled_mean(m, "pressure_tensor", "pressure");
  sum.pressure = pr.mean;
  sum.pressure_error = pr.error;
  write_background(w, sum);
  w.set_attribute("/results", "completed_origins", static_cast<std::int64_t>(completed));
}

}  // namespace fdt_detail

axis_results analyse_axes(const fdt_force_result& fr, const std::vector<std::string>& species) {
  axis_results out;
  const auto has = [&](const std::string& n) {
    return std::any_of(fr.fdt.components.begin(), fr.fdt.components.end(), [&](const auto& c) { return c.name == n; });
  };
  for (const auto& sp : species) {
    if (!has(sp + "_x") || !has(sp + "_z")) return {};
    const auto r = fr.fdt.temperature_ratio(sp + "_z", sp + "_x");
    axis_comparison c{sp, r.value, r.error, r.error > 0.0 ? (r.value - 1.0) / r.error : 0.0, true};
    c.agree = std::isfinite(c.z) && std::abs(c.z) <= 2.0;
    out.isotropy.push_back(c);
  }
  if (species.size() >= 2)
    for (const char* axis : {"x", "z"})
      out.species_ratio.emplace_back(axis, fr.fdt.temperature_ratio(species[0] + "_" + axis, species[1] + "_" + axis));
  return out;
}

trajectory_scatter scatter_of(const std::vector<fdt_result>& alone, std::size_t component) {
  trajectory_scatter s;
  std::vector<double> v, e;
  for (const auto& t : alone) {
    v.push_back(t.components.at(component).temperature.value);
    e.push_back(t.components.at(component).temperature.error);
  }
  s.count = v.size();
  if (s.count < 2) return s;
  const double n = static_cast<double>(s.count);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0.0, ee = 0.0;
  for (std::size_t k = 0; k < s.count; ++k) {
    ss += (v[k] - s.mean) * (v[k] - s.mean);
    ee += e[k] * e[k];
  }
  s.scatter = std::sqrt(ss / (n - 1.0));
  s.rms_error = std::sqrt(ee / n);
  return s;
}

}  // namespace edwards
