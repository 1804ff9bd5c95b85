// pool_fdt: independent fdt runs (their output files) pooled into one analysis. The rows are
// read back from the raw per-origin series each run wrote (fdt_results.cpp, write_raw_series)
// and go through the same twin difference and analyzer as in the run itself, so that pooling
// one file gives that run's own numbers.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <variant>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "edwards/core/units.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/parameters.hpp"
#include "edwards/protocols/run_output.hpp"
#include "edwards/protocols/summary.hpp"
#include "fdt_analysis.hpp"

namespace edwards {

namespace {

// What one input run holds: its protocol and, per trajectory, force and origin, B, chi and the
// unforced twin's chi (rows of species columns).
struct input_run {
  std::string path;
  std::map<std::string, double> protocol;  // the parameters that must agree between runs
  std::vector<double> forces;
  std::vector<int> axes{0};  // files before axes were recorded: x
  std::vector<std::string> species;
  std::vector<double> lag;
  std::size_t trajectories = 0, origins = 0;
  std::int64_t seed = 0;
  std::map<std::string, series> raw;  // the per-origin series by name
  double energy = 0.0, energy_sd = 0.0, energy_error = 0.0, pressure = 0.0, pressure_error = 0.0;
  std::vector<double> t_kin_x, t_kin_x_error, t_kin_3d;

  [[nodiscard]] bool twin() const { return protocol.at("twin") != 0.0; }
  [[nodiscard]] bool control_variate() const { return protocol.at("control_variate") != 0.0; }
  [[nodiscard]] const series& get(const std::string& name) const {
    const auto it = raw.find(name);
    if (it == raw.end())
      throw std::invalid_argument(fmt::format("pool: input '{}' has no series '{}' (not an fdt output, or written by an "
                                              "older version without per-origin series)",
                                              path, name));
    return it->second;
  }
};

// The parameters that shape what the rows mean: two runs pool only if these agree (floating
// ones to 1e-3 relative: dt follows each packing's measured pressure).
constexpr const char* protocol_keys[] = {"friction", "shear_modulus", "poisson_ratio", "restitution", "eta_n",
                                         "gamma_n", "gamma_t", "tangential_ratio", "shear_rate", "dt",
                                         "window_steps", "sample_interval", "lags", "twin", "control_variate",
                                         "einstein_factor", "fixed_window_fraction"};

input_run read_run(const std::string& path) {
  input_run r;
  r.path = path;
  const auto attr = [&](const std::string& object, const std::string& name) {
    try {
      return io::read_number(path, object, name);
    } catch (const io::io_error&) {
      throw std::invalid_argument(fmt::format("pool: input '{}' has no numeric attribute {} of {} (not an fdt output?)", path,
                                              name, object));
    }
  };
  if (attr("/results", "interrupted") != 0.0)
    throw std::invalid_argument(fmt::format("pool: input '{}' is an interrupted run: continue it with `edwards fdt "
                                            "--restart` first (only complete runs pool)",
                                            path));
  for (const auto* key : protocol_keys) r.protocol[key] = attr("/parameters", key);
  r.trajectories = static_cast<std::size_t>(attr("/parameters", "trajectories"));
  r.origins = static_cast<std::size_t>(attr("/parameters", "origins"));
  r.seed = static_cast<std::int64_t>(attr("/parameters", "seed"));
  for (std::size_t j = 0;; ++j) {
    try {
      r.forces.push_back(io::read_number(path, "/parameters", fmt::format("force_{}", j)));
    } catch (const io::io_error&) {
      break;
    }
  }
  if (r.forces.empty()) throw std::invalid_argument(fmt::format("pool: input '{}' records no force", path));
  r.protocol["fit_t_min"] = [&] {  // files before fit_t_min was recorded: the automatic window (0)
    try {
      return io::read_number(path, "/parameters", "fit_t_min");
    } catch (const io::io_error&) {
      return 0.0;
    }
  }();
  try {
    const auto text = io::read_attribute(path, "/parameters", "axes");
    const auto* name = std::get_if<std::string>(&text);
    if (name == nullptr) throw std::invalid_argument(fmt::format("pool: input '{}' records axes that are not a name", path));
    try {
      r.axes = axes_from_name(*name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("pool: input '{}': {}", path, e.what()));
    }
  } catch (const io::io_error&) {
  }
  for (auto& s : io::read_series(path))
    if (s.name.find("_origin_") != std::string::npos) r.raw.emplace(s.name, std::move(s));
  const auto& first = r.get("f0_" + fdt_detail::axis_prefix(r.axes.front()) + "response_origin_0");
  r.species = first.columns;
  r.lag = first.time;
  r.energy = attr("/results", "energy_mean");
  r.energy_sd = attr("/results", "energy_sd");
  r.energy_error = attr("/results", "energy_mean_error");
  r.pressure = attr("/results", "pressure");
  r.pressure_error = attr("/results", "pressure_error");
  for (const auto& sp : r.species) {
    const auto g = "/results/kinetic/" + sp;
    r.t_kin_x.push_back(attr(g, "T_kin_x"));
    r.t_kin_x_error.push_back(attr(g, "T_kin_x_error"));
    r.t_kin_3d.push_back(attr(g, "T_kin_3d"));
  }
  return r;
}

bool close(double a, double b) { return std::abs(a - b) <= 1e-3 * std::max(std::abs(a), std::abs(b)); }

void check_compatible(const input_run& a, const input_run& b, bool ignore_fit_window) {
  const auto differ = [&](const std::string& field, const std::string& va, const std::string& vb) {
    throw std::invalid_argument(fmt::format("pool: inputs '{}' and '{}' differ in {} ({} against {}): only runs of one "
                                            "protocol pool",
                                            a.path, b.path, field, va, vb));
  };
  for (const std::string key : protocol_keys)  // in the list's order: the physics first
    if (!close(a.protocol.at(key), b.protocol.at(key)))
      differ(key, fmt::format("{:g}", a.protocol.at(key)), fmt::format("{:g}", b.protocol.at(key)));
  if (!ignore_fit_window && !close(a.protocol.at("fit_t_min"), b.protocol.at("fit_t_min")))
    differ("fit_t_min", fmt::format("{:g}", a.protocol.at("fit_t_min")), fmt::format("{:g}", b.protocol.at("fit_t_min")));
  if (a.axes != b.axes) differ("axes", axes_name(a.axes), axes_name(b.axes));
  if (a.species != b.species)
    differ("species", fmt::format("{}", fmt::join(a.species, ",")), fmt::format("{}", fmt::join(b.species, ",")));
  if (a.lag.size() != b.lag.size()) differ("lags", fmt::format("{}", a.lag.size()), fmt::format("{}", b.lag.size()));
}

constexpr std::size_t absent = static_cast<std::size_t>(-1);

// One force of the pool. Runs may differ in their forces (a campaign runs its best resolved force
// on a few packings only, reproduce_plan.cpp): the pool's forces are the union of the inputs',
// in order of first appearance (so the first input's order is kept: its force_0 stays the
// pool's), two forces being one when they agree to 1e-3 relative. Each is pooled over exactly
// the runs that ran it, each run's series read under its own index of that force.
struct pooled_force {
  double force = 0.0;              // as the first run having it recorded it
  std::vector<std::size_t> index;  // per input run: its index j of this force (series f<j>_...), or absent
  std::vector<std::size_t> runs;   // the runs having it, in input order
};

std::vector<pooled_force> union_of_forces(const std::vector<input_run>& runs) {
  std::vector<pooled_force> out;
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t j = 0; j < runs[r].forces.size(); ++j) {
      const double f = runs[r].forces[j];
      auto it = std::find_if(out.begin(), out.end(), [&](const pooled_force& pf) { return close(pf.force, f); });
      if (it == out.end()) it = out.insert(out.end(), {f, std::vector<std::size_t>(runs.size(), absent), {}});
      // Two of one run's forces as one force of the pool would pool that run's rows twice.
      if (it->index[r] != absent)
        throw std::invalid_argument(fmt::format("pool: input '{}' has force_{} = {:g} and force_{} = {:g}, one force to "
                                                "1e-3 relative; accepted: forces that differ by more within a run",
                                                runs[r].path, it->index[r], runs[r].forces[it->index[r]], j, f));
      it->index[r] = j;
      it->runs.push_back(r);
    }
  return out;
}

enum class grouping { trajectory, run };

// The rows of one force from the trajectories `which` ((run, trajectory) pairs; every run of
// them has the force, at its own index force_index[run]), grouped by their position in `which`
// (one group per trajectory) or by their run (numbered in order of appearance: `which` holding
// every run that has the force, in order), with the twin difference done over exactly those
// rows (as run_fdt's force_data does over its trajectories).
fdt_data rows_of(const std::vector<input_run>& runs, const std::vector<std::pair<std::size_t, std::size_t>>& which,
                 const std::vector<std::size_t>& force_index, grouping by = grouping::trajectory) {
  const input_run& ref = runs.at(which.front().first);
  const auto cols = static_cast<Eigen::Index>(ref.lag.size());
  Eigen::Index rows = 0;
  for (const auto& [r, t] : which) rows += static_cast<Eigen::Index>(runs[r].origins);
  fdt_data data;
  data.lag = ref.lag;
  const std::size_t n_axes = ref.axes.size(), n_species = ref.species.size();
  for (const int a : ref.axes)
    for (const auto& sp : ref.species)
      data.components.push_back(
          {fdt_detail::component_name(sp, a, n_axes), Eigen::MatrixXd(rows, cols), Eigen::MatrixXd(rows, cols)});
  std::vector<Eigen::MatrixXd> unperturbed(data.components.size(), Eigen::MatrixXd(rows, cols));
  // The analyzer wants groups 0 .. G - 1: runs by order of appearance (a force's runs need not
  // be the first G inputs).
  std::vector<std::size_t> run_group(runs.size(), absent);
  std::size_t groups = 0;
  Eigen::Index row = 0;
  for (std::size_t g = 0; g < which.size(); ++g) {
    const auto& run = runs[which[g].first];
    const std::size_t j = force_index.at(which[g].first);
    if (j == absent)
      throw std::logic_error(fmt::format("pool: input '{}' asked for a force it did not run", run.path));
    if (run_group[which[g].first] == absent) run_group[which[g].first] = groups++;
    const auto pre = fdt_detail::trajectory_prefix(which[g].second);
    for (std::size_t k = 0; k < run.origins; ++k, ++row) {
      const auto at = fmt::format("origin_{}", k);
      for (std::size_t a = 0; a < n_axes; ++a) {
        const auto ax = fdt_detail::axis_prefix(ref.axes[a]);
        const auto force = pre + fmt::format("f{}_", j) + ax;
        const auto& b = run.get(run.twin() ? pre + "twin_" + ax + "msd_" + at : force + "msd_" + at);
        const auto& chi = run.get(force + "response_" + at);
        const series* chi0 = run.twin() ? &run.get(force + "unperturbed_response_" + at) : nullptr;
        for (std::size_t s = 0; s < n_species; ++s) {
          const auto c = static_cast<Eigen::Index>(s);
          const std::size_t index = a * n_species + s;
          data.components[index].correlation.row(row) = b.values.col(c).head(cols).transpose();
          data.components[index].response.row(row) = chi.values.col(c).head(cols).transpose();
          if (chi0) unperturbed[index].row(row) = chi0->values.col(c).head(cols).transpose();
        }
      }
      data.group.push_back(by == grouping::run ? run_group[which[g].first] : g);
    }
  }
  if (ref.twin()) fdt_detail::subtract_twin(data, unperturbed, ref.control_variate());
  fdt_detail::prepend_axis_means(data, ref.species, n_axes);
  return data;
}

}  // namespace

void fdt_pool_parameters::validate() const {
  require_range("inputs", static_cast<double>(inputs.size()), !inputs.empty(), "at least one fdt output file");
  require_range("t_min", t_min, std::isfinite(t_min) && t_min >= 0.0, "finite, >= 0 (0: the inputs' own fit window)");
  const std::set<std::string> distinct(inputs.begin(), inputs.end());
  if (distinct.size() != inputs.size())
    throw std::invalid_argument("pool: an input file is named twice (its trajectories would count twice)");
  for (const auto& in : inputs)
    if (in == output) throw std::invalid_argument("pool: the output '" + output + "' is also an input");
}

fdt_summary pool_fdt(const fdt_pool_parameters& p, io::run_metadata meta) {
  p.validate();
  std::vector<input_run> runs;
  for (const auto& in : p.inputs) {
    runs.push_back(read_run(in));
    if (runs.size() > 1) check_compatible(runs.front(), runs.back(), p.t_min > 0.0);
  }
  const input_run& ref = runs.front();
  fdt_options analysis;
  analysis.einstein_factor = ref.protocol.at("einstein_factor");
  analysis.window.min_fraction = ref.protocol.at("fixed_window_fraction");
  const double t_min = p.t_min > 0.0 ? p.t_min : ref.protocol.at("fit_t_min");
  if (t_min > 0.0) analysis.window.t_min = t_min;
  const fdt_analyzer analyzer(analysis);

  meta.subcommand = "pool";
  meta.seed = static_cast<std::uint64_t>(ref.seed);
  for (const auto* key : protocol_keys) meta.set(key, io::read_attribute(ref.path, "/parameters", key));  // as recorded
  meta.set("fit_t_min", t_min).set("axes", axes_name(ref.axes));
  const auto forces = union_of_forces(runs);
  for (std::size_t j = 0; j < forces.size(); ++j) meta.set(fmt::format("force_{}", j), forces[j].force);
  std::size_t total = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    meta.set(fmt::format("input_{}", r), runs[r].path);
    meta.set(fmt::format("input_{}_seed", r), runs[r].seed);
    meta.set(fmt::format("input_{}_trajectories", r), static_cast<std::int64_t>(runs[r].trajectories));
    total += runs[r].trajectories;
  }
  meta.set("inputs", static_cast<std::int64_t>(runs.size())).set("trajectories", static_cast<std::int64_t>(total));

  fdt_summary sum;
  sum.species = ref.species;
  sum.trajectories = total;
  sum.runs = runs.size();
  sum.dt = ref.protocol.at("dt");
  // Independent runs are the jackknife groups once there are enough of them for the analyzer to
  // use groups (4): trajectories of one packing share its volume and structure, and with them an
  // offset of T_dyn common to both species (measured: across 16 packings the two species' T_dyn
  // correlate 0.67 and scatter 1.4 times as much as 16 trajectories of one packing; their ratio
  // scatters the same), so a jackknife over trajectories gives the error of these packings'
  // T_dyn, not of the packing ensemble's. With fewer runs the groups stay the trajectories. Per
  // force: the runs that have it.
  const auto by_run = [](const pooled_force& pf) { return pf.runs.size() >= 4; };
  std::string few;  // the forces whose errors miss the spread between packings
  std::size_t n_few = 0;
  for (const auto& pf : forces)
    if (!by_run(pf) && pf.runs.size() >= 2)
      few += fmt::format("{}f = {:g} ({} runs)", n_few++ == 0 ? "" : ", ", pf.force, pf.runs.size());
  if (!few.empty())
    spdlog::warn("pool: {}: fewer than 4 runs, so errors over trajectories at {}, which miss the spread between "
                 "packings (pool 4 or more independent packings at a force for the packing ensemble's error)",
                 few, n_few == 1 ? "that force" : "those forces");
  for (const auto& pf : forces) {
    std::vector<std::pair<std::size_t, std::size_t>> all;  // the force's trajectories
    for (const auto r : pf.runs)
      for (std::size_t t = 0; t < runs[r].trajectories; ++t) all.emplace_back(r, t);
    const auto grouped = rows_of(runs, all, pf.index, by_run(pf) ? grouping::run : grouping::trajectory);
    fdt_force_result fr{pf.force, analyzer.analyze(grouped), {}, {}, std::nullopt, pf.runs.size()};
    if (by_run(pf)) fr.by_trajectory = analyzer.analyze(rows_of(runs, all, pf.index));
    if (all.size() >= 2)
      for (const auto& rt : all)
        if (runs[rt.first].origins >= 2) fr.trajectories.push_back(analyzer.analyze(rows_of(runs, {rt}, pf.index)));
    if (pf.runs.size() >= 2)
      for (const auto r : pf.runs) {
        std::vector<std::pair<std::size_t, std::size_t>> mine;
        for (const auto& rt : all)
          if (rt.first == r) mine.push_back(rt);
        fr.runs.push_back(analyzer.analyze(rows_of(runs, mine, pf.index)));
      }
    sum.per_force.push_back(std::move(fr));
  }
  // Background means: the runs' own (every run's, whichever forces it ran), weighted by their
  // trajectories. Their errors: as the T_dyn errors, over the runs when there are 4 or more (the
  // spread between packings: 8 packings sheared at 6.9-17 MPa, while each run's own error of its
  // pressure was ~0.1 MPa), else from the runs' own errors as independent runs.
  const auto weighted = [&](auto value) {
    double v = 0.0;
    for (const auto& r : runs) v += value(r) * static_cast<double>(r.trajectories);
    return v / static_cast<double>(total);
  };
  const bool background_by_run = runs.size() >= 4;  // every run has a background
  const auto weighted_error_of = [&](auto value, auto error) {
    double v = 0.0;
    if (background_by_run) {
      const double mean = weighted(value);
      for (const auto& r : runs) v += std::pow((value(r) - mean) * static_cast<double>(r.trajectories), 2);
      v *= static_cast<double>(runs.size()) / static_cast<double>(runs.size() - 1);
    } else {
      for (const auto& r : runs) v += std::pow(error(r) * static_cast<double>(r.trajectories), 2);
    }
    return std::sqrt(v) / static_cast<double>(total);
  };
  sum.energy_mean = weighted([](const input_run& r) { return r.energy; });
  // The sd over every sample of every run: the runs' own spread and the spread of their means.
  sum.energy_sd = std::sqrt(weighted([&](const input_run& r) {
    return r.energy_sd * r.energy_sd + (r.energy - sum.energy_mean) * (r.energy - sum.energy_mean);
  }));
  sum.energy_error = weighted_error_of([](const input_run& r) { return r.energy; },
                                       [](const input_run& r) { return r.energy_error; });
  sum.pressure = weighted([](const input_run& r) { return r.pressure; });
  sum.pressure_error = weighted_error_of([](const input_run& r) { return r.pressure; },
                                         [](const input_run& r) { return r.pressure_error; });
  for (std::size_t s = 0; s < ref.species.size(); ++s) {
    sum.kinetic_temperature_x.push_back(weighted([&](const input_run& r) { return r.t_kin_x[s]; }));
    sum.kinetic_temperature_x_error.push_back(weighted_error_of([&](const input_run& r) { return r.t_kin_x[s]; },
                                                                [&](const input_run& r) { return r.t_kin_x_error[s]; }));
    sum.kinetic_temperature_3d.push_back(weighted([&](const input_run& r) { return r.t_kin_3d[s]; }));
  }

  run_output out(p.output, meta);
  for (std::size_t j = 0; j < sum.per_force.size(); ++j) fdt_detail::write_force_result(out.writer(), j, sum.per_force[j], sum.species);
  fdt_detail::write_background(out.writer(), sum);
  out.writer().set_attribute("/results", "inputs", static_cast<std::int64_t>(runs.size()));
  out.finish();
  fdt_parameters fp;
  fp.output = p.output;
  fp.axes = ref.axes;
  write_fdt_summary(summary_path(p.output), sum, fp, meta);
  return sum;
}

}  // namespace edwards
