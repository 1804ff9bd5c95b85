// Checkpoint glue of the population experiment: the populations (every replica's sampler,
// families, level records, position), the measurements so far and where the run stands, under
// "population.*" in the checkpoint's blobs.
#include <stdexcept>

#include <fmt/core.h>

#include "../sampler_archive.hpp"
#include "detail.hpp"

namespace edwards::population_detail {

namespace {

// Level records: one row each [stage, level, index, ln_z, effective_size, families, T_aux, T_star].
Eigen::MatrixXd levels_matrix(const std::vector<population_level>& levels) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(levels.size()), 8);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const auto& l = levels[k];
    m.row(static_cast<Eigen::Index>(k)) << double(l.stage), double(l.level), double(l.index), l.ln_z, l.effective_size,
        double(l.families), l.point.at("T_aux"), l.point.at("T_star");
  }
  return m;
}

std::vector<population_level> levels_from(const Eigen::MatrixXd& m) {
  std::vector<population_level> out;
  for (Eigen::Index k = 0; k < m.rows(); ++k) {
    population_level l;
    l.stage = static_cast<std::uint64_t>(m(k, 0));
    l.level = static_cast<std::uint64_t>(m(k, 1));
    l.index = static_cast<std::uint64_t>(m(k, 2));
    l.ln_z = m(k, 3);
    l.effective_size = m(k, 4);
    l.families = static_cast<std::size_t>(m(k, 5));
    l.point = {{"T_aux", m(k, 6)}, {"T_star", m(k, 7)}};
    out.push_back(std::move(l));
  }
  return out;
}

void save_population(const annealer& pop, archive& a, const std::string& key) {
  for (std::size_t r = 0; r < pop.replicas().size(); ++r) save_sampler(pop.replicas()[r], a, fmt::format("{}.r{}", key, r));
  std::vector<std::int64_t> fam(pop.families().begin(), pop.families().end());
  a.put_integers(key + ".families", fam);
  a.put(key + ".levels", levels_matrix(pop.levels()));
  a.put(key + ".log_weights", Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(
                                  pop.log_weights().data(), 1, static_cast<Eigen::Index>(pop.log_weights().size()))));
  a.put_integers(key + ".position", {static_cast<std::int64_t>(pop.position().stage),
                                     static_cast<std::int64_t>(pop.position().level)});
}

annealer restore_population(const archive& a, const std::string& key, const particle_state& grains,
                            const population_parameters& p) {
  const auto field = make_field(p);
  std::vector<sampler> reps;
  for (std::size_t r = 0; r < p.replicas; ++r) reps.push_back(restore_sampler(a, fmt::format("{}.r{}", key, r), grains, field));
  std::vector<std::uint64_t> fam;
  for (auto v : a.get_integers(key + ".families")) fam.push_back(static_cast<std::uint64_t>(v));
  const auto pos = a.get_integers(key + ".position");
  if (pos.size() != 2 || pos[0] < 0 || pos[1] < 0)
    throw std::invalid_argument("checkpoint: '" + key + ".position' is not [stage, level] >= 0");
  const auto& lw = a.matrix(key + ".log_weights", 1, static_cast<Eigen::Index>(p.replicas));
  std::vector<double> weights(lw.data(), lw.data() + lw.size());
  return annealer::restore(std::move(reps), std::move(fam), std::move(weights), levels_from(a.matrix(key + ".levels", -1, 8)),
                           {static_cast<std::uint64_t>(pos[0]), static_cast<std::uint64_t>(pos[1])}, make_log_density(p),
                           options_of(p));
}

}  // namespace

Eigen::MatrixXd trace_matrix(const std::vector<std::array<double, 9>>& trace) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(trace.size()), 9);
  for (std::size_t k = 0; k < trace.size(); ++k)
    for (std::size_t c = 0; c < 9; ++c) m(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = trace[k][c];
  return m;
}

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? "," : "") + v[k];
  return s;
}
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= s.size() && !s.empty()) {
    const auto next = s.find(',', at);
    out.push_back(s.substr(at, next == std::string::npos ? std::string::npos : next - at));
    if (next == std::string::npos) break;
    at = next + 1;
  }
  return out;
}

}  // namespace

restart_parameters restart_key(const population_parameters& p, double t_dyn) {
  restart_parameters r;
  r.push_back({"start", "--start", p.start});
  r.push_back({"t_melt", "--t-melt", p.t_melt});
  r.push_back({"t_star_a", "--t-star-a", p.t_star_a});
  r.push_back({"t_aux_a", "--t-aux-a", p.t_aux_a});
  r.push_back({"t_star_b", "--t-star-b", p.t_star_b});
  r.push_back({"t_aux_b", "--t-aux-b", p.t_aux_b});
  r.push_back({"t_aux_end", "--t-aux-end", p.t_aux_end});
  r.push_back({"t_aux_reweight", "--t-aux-reweight", p.t_aux_reweight});
  r.push_back({"reweight", "--no-reweight", static_cast<std::int64_t>(p.reweight)});
  r.push_back({"quench_temperature", "--quench-temperature", p.quench_temperature});
  r.push_back({"t_dyn", "--t-dyn, or the T_dyn of --reference", t_dyn});
  r.push_back({"curve_points", "--curve-points", static_cast<std::int64_t>(p.curve_points)});
  r.push_back({"curve_span", "--curve-span", p.curve_span});
  r.push_back({"curve_centre", "--curve-centre", p.curve_centre});
  r.push_back({"curve_from", "--curve-from", p.curve_from});
  r.push_back({"t_aux_ramp_steps", "--t-aux-ramp-steps", static_cast<std::int64_t>(p.t_aux_ramp_steps)});
  r.push_back({"paper_paths", "--paper-paths", static_cast<std::int64_t>(p.paper_paths)});
  r.push_back({"path2_factor", "--path2-factor", p.path2_factor});
  r.push_back({"replicas", "--replicas", static_cast<std::int64_t>(p.replicas)});
  r.push_back({"steps_per_level", "--steps-per-level", static_cast<std::int64_t>(p.steps_per_level)});
  r.push_back({"melt_steps", "--melt-steps", static_cast<std::int64_t>(p.melt_steps)});
  r.push_back({"melt_to_a_steps", "--melt-to-a-steps", static_cast<std::int64_t>(p.melt_to_a_steps)});
  r.push_back({"equilibrate_steps", "--equilibrate-steps", static_cast<std::int64_t>(p.equilibrate_steps)});
  r.push_back({"a_to_b_steps", "--a-to-b-steps", static_cast<std::int64_t>(p.a_to_b_steps)});
  r.push_back({"hold_b_steps", "--hold-b-steps", static_cast<std::int64_t>(p.hold_b_steps)});
  r.push_back({"path_steps", "--path-steps", static_cast<std::int64_t>(p.path_steps)});
  r.push_back({"hold_end_steps", "--hold-end-steps", static_cast<std::int64_t>(p.hold_end_steps)});
  r.push_back({"quench_steps", "--quench-steps", static_cast<std::int64_t>(p.quench_steps)});
  r.push_back({"dt", "--dt", p.dt});
  r.push_back({"gamma", "--gamma", p.gamma});
  r.push_back({"quench_gamma", "--quench-gamma", p.quench_gamma});
  r.push_back({"dt_safety", "--dt-safety", p.dt_safety});
  r.push_back({"seed", "--seed", static_cast<std::int64_t>(p.seed)});
  r.push_back({"shear_modulus", "--shear-modulus", p.shear_modulus});
  r.push_back({"poisson_ratio", "--poisson-ratio", p.poisson_ratio});
  r.push_back({"blocked_tolerance", "--blocked-tolerance", p.blocked_tolerance});
  r.push_back({"minimize_steps", "--minimize-steps", static_cast<std::int64_t>(p.minimize_steps)});
  r.push_back({"hessian", "--no-hessian", static_cast<std::int64_t>(p.hessian)});
  r.push_back({"exchange_sweeps", "--exchange-sweeps", static_cast<std::int64_t>(p.exchange_sweeps)});
  r.push_back({"exchange_step", "--exchange-step", p.exchange_step});
  r.push_back({"exchange_radius", "--exchange-radius", p.exchange_radius});
  r.push_back({"exchange_move", "--exchange-move", p.exchange_move});
  r.push_back({"exchange_burn_in", "--exchange-burn-in", p.exchange_burn_in});
  r.push_back({"exchange_stress_field", "--exchange-stress-field", p.exchange_stress_field});
  r.push_back({"shear_frames", "--shear-frames", static_cast<std::int64_t>(p.shear_frames)});
  r.push_back({"shear_after_strain", "--shear-after-strain", p.shear_after_strain});
  return r;
}

void save_run(const population_run& run, io::checkpoint& c, const io::loaded_packing& grains) {
  c.state = grains.state;
  c.box = grains.box;
  c.step = run.replica_steps;
  c.dt = run.current ? run.current->replicas().front().parameters().dt : 1.0;
  archive a;
  a.put_integers("population.where", {static_cast<std::int64_t>(run.start_index), static_cast<std::int64_t>(run.at),
                                      static_cast<std::int64_t>(run.branch), static_cast<std::int64_t>(run.replica_steps),
                                      run.current ? 1 : 0, run.at_b ? 1 : 0,
                                      static_cast<std::int64_t>(run.results.size()), run.at_a ? 1 : 0});
  if (run.current) save_population(*run.current, a, "population.current");
  if (run.at_b) save_population(*run.at_b, a, "population.at_b");
  if (run.at_a) save_population(*run.at_a, a, "population.at_a");
  for (std::size_t s = 0; s < run.results.size(); ++s) {
    const auto& r = run.results[s];
    const std::string key = fmt::format("population.result{}", s);
    a.put(key + ".start", r.start);
    std::vector<std::string> names;
    Eigen::MatrixXd temps(static_cast<Eigen::Index>(r.points.size()), 2);
    for (std::size_t k = 0; k < r.points.size(); ++k) {
      names.push_back(r.points[k].name);
      temps.row(static_cast<Eigen::Index>(k)) << r.points[k].t_star, r.points[k].t_aux;
      a.put(fmt::format("{}.point{}", key, k), r.points[k].samples);
    }
    a.put(key + ".points", join(names));
    a.put(key + ".temperatures", std::move(temps));
    std::vector<std::string> bnames;
    Eigen::MatrixXd diag(static_cast<Eigen::Index>(r.branches.size()), 3);
    for (std::size_t k = 0; k < r.branches.size(); ++k) {
      bnames.push_back(r.branches[k].name);
      diag.row(static_cast<Eigen::Index>(k)) << r.branches[k].ln_z, r.branches[k].effective_size_min,
          double(r.branches[k].families_min);
    }
    a.put(key + ".branches", join(bnames));
    a.put(key + ".diagnostics", std::move(diag));
    a.put(key + ".trunk_levels", levels_matrix(r.trunk_levels));
    a.put(key + ".trace", trace_matrix(r.trace));
    a.put_integers(key + ".finished", {r.finished ? 1 : 0});
  }
  put_archive(c, a);
}

void restore_run(population_run& run, const io::checkpoint& c, const population_parameters& p) {
  const archive a = archive_of(c);
  const auto w = a.get_integers("population.where");
  if (w.size() != 8 || w[0] < 0 || w[1] < 0 || w[1] > 2 || w[2] < 0 || w[3] < 0 || w[6] < 0)
    throw std::invalid_argument("checkpoint: 'population.where' is not a position of this experiment");
  run.start_index = static_cast<std::size_t>(w[0]);
  run.at = static_cast<phase>(w[1]);
  run.branch = static_cast<std::size_t>(w[2]);
  run.replica_steps = static_cast<std::uint64_t>(w[3]);
  if (run.start_index > run.starts.size() || run.branch > run.endpoints.size())
    throw std::invalid_argument("checkpoint: 'population.where' names a start or branch this plan does not have");
  if (w[4]) run.current.emplace(restore_population(a, "population.current", c.state, p));
  if (w[5]) run.at_b.emplace(restore_population(a, "population.at_b", c.state, p));
  if (w[7]) run.at_a.emplace(restore_population(a, "population.at_a", c.state, p));
  run.results.clear();
  for (std::int64_t s = 0; s < w[6]; ++s) {
    const std::string key = fmt::format("population.result{}", s);
    population_start_result r;
    r.start = a.string(key + ".start");
    const auto names = split(a.string(key + ".points"));
    const auto& temps = a.matrix(key + ".temperatures", static_cast<Eigen::Index>(names.size()), 2);
    for (std::size_t k = 0; k < names.size(); ++k)
      r.points.push_back(make_point(names[k], temps(static_cast<Eigen::Index>(k), 0), temps(static_cast<Eigen::Index>(k), 1),
                                    a.matrix(fmt::format("{}.point{}", key, k), -1, population_columns), p));
    const auto bnames = split(a.string(key + ".branches"));
    const auto& diag = a.matrix(key + ".diagnostics", static_cast<Eigen::Index>(bnames.size()), 3);
    for (std::size_t k = 0; k < bnames.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      r.branches.push_back({bnames[k], diag(i, 0), diag(i, 1), static_cast<std::size_t>(diag(i, 2))});
    }
    r.trunk_levels = levels_from(a.matrix(key + ".trunk_levels", -1, 8));
    const auto& tr = a.matrix(key + ".trace", -1, 9);
    for (Eigen::Index k = 0; k < tr.rows(); ++k) {
      std::array<double, 9> row{};
      for (Eigen::Index col = 0; col < 9; ++col) row[static_cast<std::size_t>(col)] = tr(k, col);
      r.trace.push_back(row);
    }
    const auto fin = a.get_integers(key + ".finished");
    r.finished = fin.size() == 1 && fin[0] == 1;
    run.results.push_back(std::move(r));
  }
}

}  // namespace edwards::population_detail
