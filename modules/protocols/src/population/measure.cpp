// Measurements of a population: per-replica rows, moments over families, quench to blocked
// states, and the diagnostics of a branch's levels.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <spdlog/spdlog.h>

#include "edwards/core/rng.hpp"

#include "detail.hpp"
#include "edwards/core/parallel.hpp"
#include "edwards/ensembles/blocked_state.hpp"
#include "edwards/ensembles/fire_minimizer.hpp"
#include "edwards/ensembles/hessian.hpp"
#include "edwards/io/snapshot.hpp"

#include <fmt/core.h>

namespace edwards::population_detail {

Eigen::MatrixXd measure_rows(const std::vector<sampler>& states, const std::vector<std::uint64_t>& families,
                             const std::vector<sampler>& before, double blocked_tolerance, bool hessian) {
  const auto n = static_cast<Eigen::Index>(states.size());
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(n, population_columns);
  parallel_for(states.size(), [&](std::size_t r) {
    const auto& d = states[r];
    const auto rep = report_blocked_state(d.field());
    const auto i = static_cast<Eigen::Index>(r);
    rows(i, col_energy) = d.energy();
    rows(i, col_e_block) = d.e_block();
    // The configuration's pressure: the contact virial alone (the sampler's velocities are at its
    // own temperature theta, not a granular temperature).
    rows(i, col_pressure) = d.totals().virial.trace() / (3.0 * d.box().volume());
    rows(i, col_shear_stress) = yz_virial(d.totals()) / d.box().volume();
    rows(i, col_coordination) = rep.mean_coordination;
    rows(i, col_blocked) = rep.contacts > 0 && rep.max_force_ratio <= blocked_tolerance ? 1.0 : 0.0;
    rows(i, col_family) = static_cast<double>(families[r]);
    rows(i, col_energy_before_quench) = before[r].energy();
    rows(i, col_jammed) = rep.jammed() ? 1.0 : 0.0;
    rows(i, col_rattlers) = static_cast<double>(rep.rattlers);
    if (rep.mean_contact_force > 0.0)
      for (const auto& c : d.field().contacts()) {
        const int bin = std::min(force_bins - 1, static_cast<int>(c.force / rep.mean_contact_force / force_bin_width));
        rows(i, col_force_histogram + bin) += 1.0;
      }
    if (hessian) {
      const auto sp = analyse_hessian(energy_hessian(d.field(), d.state().n()));
      rows(i, col_log_det) = sp.log_pseudo_determinant;
      rows(i, col_nonzero_modes) = sp.nonzero_modes;
      rows(i, col_negative_modes) = sp.negative_modes;
    }
  });
  return rows;
}

namespace {

// The flat-measure mean of E over the replicas with the modal number of non-zero modes, and its
// error by a bootstrap over families.
void flat_measure(population_point& pt, const Eigen::MatrixXd& samples, const population_parameters& p) {
  std::map<int, int> count;
  for (Eigen::Index r = 0; r < samples.rows(); ++r)
    if (samples(r, col_nonzero_modes) > 0) ++count[static_cast<int>(samples(r, col_nonzero_modes))];
  if (count.empty()) return;
  const int modes = std::max_element(count.begin(), count.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
  std::vector<Eigen::Index> used;
  double top = -1e300;
  for (Eigen::Index r = 0; r < samples.rows(); ++r)
    if (static_cast<int>(samples(r, col_nonzero_modes)) == modes) {
      used.push_back(r);
      top = std::max(top, samples(r, col_log_det));
    }
  auto weighted = [&](const std::vector<Eigen::Index>& rows) {
    double sw = 0.0, swe = 0.0, sw2 = 0.0;
    for (auto r : rows) {
      const double w = std::exp(samples(r, col_log_det) - top);
      sw += w, swe += w * samples(r, col_energy), sw2 += w * w;
    }
    return std::array<double, 2>{swe / sw, sw * sw / sw2};
  };
  const auto full = weighted(used);
  pt.flat_states = used.size();
  pt.flat_effective = full[1];
  // Bootstrap over the families of the rows used (statistics.hpp's bootstrap, families as blocks).
  std::map<double, std::vector<Eigen::Index>> by_family;
  for (auto r : used) by_family[samples(r, col_family)].push_back(r);
  std::vector<const std::vector<Eigen::Index>*> fam;
  for (const auto& [id, rows] : by_family) fam.push_back(&rows);
  double error = std::nan("");
  if (fam.size() >= 2) {
    const auto boot = bootstrap(
        static_cast<int>(fam.size()),
        [&](const std::vector<int>& pick) {
          std::vector<Eigen::Index> rows;
          for (int k : pick) rows.insert(rows.end(), fam[static_cast<std::size_t>(k)]->begin(), fam[static_cast<std::size_t>(k)]->end());
          return weighted(rows)[0];
        },
        p.bootstrap_resamples, counter_rng(p.seed + 21));
    error = boot.error;
  }
  pt.energy_flat = {full[0], error};
}

}  // namespace

population_point make_point(std::string name, double t_star, double t_aux, Eigen::MatrixXd samples,
                            const population_parameters& p) {
  population_point pt;
  pt.name = std::move(name);
  pt.t_star = t_star;
  pt.t_aux = t_aux;
  const auto n = static_cast<std::size_t>(samples.rows());
  std::vector<std::size_t> family(n);
  for (std::size_t r = 0; r < n; ++r) family[r] = static_cast<std::size_t>(samples(static_cast<Eigen::Index>(r), col_family));
  auto column = [&](int c) {
    std::vector<double> v(n);
    for (std::size_t r = 0; r < n; ++r) v[r] = samples(static_cast<Eigen::Index>(r), c);
    return v;
  };
  // One bootstrap seed per quantity, fixed: the errors are reproducible.
  pt.energy = moments_over_blocks(column(col_energy), family, p.bootstrap_resamples, p.seed + 11);
  pt.e_block = moments_over_blocks(column(col_e_block), family, p.bootstrap_resamples, p.seed + 12);
  pt.pressure = moments_over_blocks(column(col_pressure), family, p.bootstrap_resamples, p.seed + 13);
  pt.coordination = moments_over_blocks(column(col_coordination), family, p.bootstrap_resamples, p.seed + 14);
  pt.shear_stress = moments_over_blocks(column(col_shear_stress), family, p.bootstrap_resamples, p.seed + 15);
  pt.blocked_fraction = samples.col(col_blocked).mean();
  pt.jammed_fraction = samples.col(col_jammed).mean();
  const Eigen::VectorXd counts = samples.middleCols(col_force_histogram, force_bins).colwise().sum().transpose();
  pt.force_distribution = counts.sum() > 0.0 ? Eigen::VectorXd(counts / (counts.sum() * force_bin_width))
                                              : Eigen::VectorXd::Zero(force_bins);
  pt.families = pt.energy.blocks;
  flat_measure(pt, samples, p);
  pt.samples = std::move(samples);
  return pt;
}

population_point measure_population(const annealer& pop, const std::string& name, const population_parameters& p) {
  const auto& last = pop.levels().back().point;
  return make_point(name, last.at("T_star"), last.at("T_aux"),
                    measure_rows(pop.replicas(), pop.families(), pop.replicas(), p.blocked_tolerance, false), p);
}

namespace {

// The quench (T* = T_aux = quench_temperature), then FIRE from where it ended to the nearest
// minimum of E, replica by replica on all cores (each replica's work is its own: the numbers do not
// depend on the thread count).
void quench_to_blocked(std::vector<sampler>& reps, const population_parameters& p, const std::string& name) {
  const std::vector<stage_t> quench{make_quench(p)};
  std::vector<int> converged(reps.size(), 0);
  std::vector<std::uint64_t> steps(reps.size(), 0);
  fire_parameters fire;
  fire.max_steps = std::max<std::uint64_t>(1, p.minimize_steps);
  fire.force_tolerance = 0.5 * p.blocked_tolerance;
  parallel_for_uneven(reps.size(), [&](std::size_t r) {
    annealing_scheduler<sampler> s;
    s.run(reps[r], quench);
    if (p.minimize_steps > 0) {
      const auto fr = fire_minimize(reps[r].state(), reps[r].box(), reps[r].field(), fire);
      converged[r] = fr.converged ? (fr.stress_free ? 2 : 1) : 0;
      steps[r] = fr.steps;
      reps[r].compute_forces();
    }
  });
  if (p.minimize_steps > 0) {
    const auto count = [&](int v) { return std::count(converged.begin(), converged.end(), v); };
    spdlog::info("population: {}: FIRE took {} of {} replicas to force balance and {} to a stress-free state "
                 "(E below 1e-12 of its start: unjammed); at most {} steps, limit {}",
                 name, count(1), reps.size(), count(2), *std::max_element(steps.begin(), steps.end()), p.minimize_steps);
  }
}

}  // namespace

population_point measure_quenched(const annealer& pop, const std::string& name, const population_parameters& p) {
  std::vector<sampler> quenched = pop.replicas();
  quench_to_blocked(quenched, p, name);
  const auto& last = pop.levels().back().point;
  return make_point(name, last.at("T_star"), last.at("T_aux"),
                    measure_rows(quenched, pop.families(), pop.replicas(), p.blocked_tolerance, p.hessian), p);
}

std::vector<int> shear_frame_picks(const population_parameters& p, std::size_t count) {
  const int frames = io::snapshot_frames(p.shear_trajectory);
  std::vector<int> usable;
  if (frames > 0) {
    const double first = io::read_snapshot(p.shear_trajectory, 0).box.strain();
    for (int k = 1; k < frames; ++k)
      if (io::read_snapshot(p.shear_trajectory, k).box.strain() - first >= p.shear_after_strain) usable.push_back(k);
  }
  const auto n = usable.size();
  std::vector<int> pick;
  const std::size_t k = std::min(count, n);
  for (std::size_t j = 0; j < k; ++j) pick.push_back(usable[(j * n) / k]);
  return pick;
}

population_point measure_shear_inherent(const population_parameters& p) {
  const auto pick = shear_frame_picks(p, p.shear_frames);
  if (pick.size() < 2)
    throw std::invalid_argument(fmt::format(
        "population: shear_trajectory '{}' has {} frames past its transient (shear_after_strain = {}); the inherent "
        "structures need at least 2 (frame 0 is left out); accepted: an fdt or shear file with more frames, a smaller "
        "shear_after_strain, or shear_frames = 0",
        p.shear_trajectory, pick.size(), p.shear_after_strain));
  std::vector<sampler> reps;
  std::vector<std::uint64_t> family;
  for (std::size_t j = 0; j < pick.size(); ++j) {
    auto frame = io::read_snapshot(p.shear_trajectory, pick[j]);
    auxiliary_langevin_parameters lp;
    lp.t_star = lp.t_aux = p.quench_temperature;
    lp.dt = p.dt;
    lp.gamma = p.quench_gamma > 0.0 ? p.quench_gamma : p.gamma;
    lp.dt_safety = p.dt_safety;
    lp.seed = population::replica_seed(p.seed, 3, j);
    frame.state.v.setZero();  // the grains' shear velocities are not the sampler's: start at rest
    frame.box.set_shear_rate(0.0);
    reps.emplace_back(std::move(frame.state), frame.box, make_field(p), lp);
    family.push_back(j);
  }
  const std::vector<sampler> before = reps;
  quench_to_blocked(reps, p, "shear_inherent");
  return make_point("shear_inherent", 0.0, 0.0, measure_rows(reps, family, before, p.blocked_tolerance, p.hessian), p);
}

population_branch_diagnostics diagnose(const std::string& name, const std::vector<population_level>& levels,
                                       std::size_t from_level) {
  population_branch_diagnostics d;
  d.name = name;
  d.effective_size_min = 1e300;
  d.families_min = static_cast<std::size_t>(-1);
  for (std::size_t k = from_level; k < levels.size(); ++k) {
    d.effective_size_min = std::min(d.effective_size_min, levels[k].effective_size);
    d.families_min = std::min(d.families_min, levels[k].families);
  }
  if (from_level >= levels.size()) d.effective_size_min = 0.0, d.families_min = 0;
  d.ln_z = levels.empty() ? 0.0 : levels.back().ln_z;
  return d;
}

}  // namespace edwards::population_detail
