// The anneal experiment's summary: blocked-state reports at A, B and every path's end, T_Edw,
// the same-route spread and the path-independence comparison.
#include <algorithm>
#include <cmath>

#include "detail.hpp"
#include "edwards/ensembles/fire_minimizer.hpp"

namespace edwards::anneal_detail {

void summarize(const anneal_run& run, const anneal_parameters& p, const shear_reference& reference,
               anneal_summary& sum) {
  // Reports from the samplers as they were when each phase ended: the samplers have no hidden
  // state, so a restored one gives the same report.
  sum.energy_a_first_half = run.energy_a_first_half;
  sum.energy_a_second_half = run.energy_a_second_half;
  sum.e_block_equipartition_a = run.e_block_equipartition_a;
  if (run.at_a) sum.at_a = report_blocked_state(run.at_a->field());
  if (run.at > phase::a_to_b) sum.at_b = report_blocked_state(run.trunk->field());
  const auto trunk_clamped = run.trunk->clamped_steps();
  for (std::size_t k = 0; k < run.finals.size(); ++k) {
    const auto& d = run.finals[k];
    const auto& rec = *run.recs[k];
    const auto& plan = run.routes[k];
    anneal_path_result r;
    r.name = plan.name;
    r.description = plan.description;
    r.t_star_end = plan.t_star_end;
    r.from_branch_point = k < run.from_b;
    r.replica = r.name == "path1_replica";
    // E at the last step before the quench (every stage records its final step).
    const auto before = static_cast<long long>(d.step_count() - p.quench_steps);
    const auto it = std::find(rec.s.step.begin(), rec.s.step.end(), before);
    r.energy_before_quench = it != rec.s.step.end() ? rec.s.values(it - rec.s.step.begin(), 0) : d.energy();
    r.report = report_blocked_state(d.field());
    if (p.minimize_steps > 0) {
      // Deterministic and cheap beside the path: recomputed from the final state on every
      // summary (a restored run gives the same), never fed back into the checkpointed sampler.
      sampler minimized = d;
      fire_parameters fire;
      fire.max_steps = p.minimize_steps;
      fire.force_tolerance = 0.5 * p.blocked_tolerance;
      fire_minimize(minimized.state(), minimized.box(), minimized.field(), fire);
      minimized.compute_forces();
      r.report = report_blocked_state(minimized.field());
    }
    r.z_score = reference.z_score(r.report.energy);
    r.percentile = reference.percentile(r.report.energy);
    r.frame = run.final_frames[k];
    // Copies of B carry the trunk's count; route 2 and the replica are fresh samplers.
    sum.clamped_steps += d.clamped_steps() - (r.from_branch_point ? trunk_clamped : 0);
    sum.paths.push_back(r);
  }

  // T_Edw from every endpoint reached from B.
  {
    std::vector<double> ts, es, pre;
    std::vector<std::string> names;
    for (const auto& r : sum.paths)
      if (r.from_branch_point && !r.replica) {
        ts.push_back(r.t_star_end);
        es.push_back(r.report.energy);
        pre.push_back(r.energy_before_quench);
        names.push_back(r.name);
      }
    if (ts.size() >= 2) {
      sum.t_edw = find_edwards_temperature(ts, es, names, reference.energy_mean, sum.t_dyn);
      sum.t_edw_before_quench = find_edwards_temperature(ts, pre, names, reference.energy_mean, sum.t_dyn);
    }
    // Same-route spread: residual sd about a straight line in log T* over all endpoints from B.
    if (ts.size() >= 3) {
      std::vector<double> lx(ts.size());
      for (std::size_t k = 0; k < ts.size(); ++k) lx[k] = std::log10(ts[k]);
      const auto fit = fit_line(lx, es);
      sum.endpoint_scatter = std::sqrt(fit.chi2 / fit.dof);
    }
  }
  const auto find = [&](const std::string& name) -> const anneal_path_result* {
    for (const auto& r : sum.paths)
      if (r.name == name) return &r;
    return nullptr;
  };
  if (const auto *p1 = find("path1"), *r2 = find("route2"), *p1b = find("path1_replica"); p1 && r2 && p1b) {
    // One replica: |E1 - E1'| / sqrt(2) estimates the sd of the final E of one run (one degree of
    // freedom, so a rough scale); the scatter about the fit is used when it is larger.
    sum.has_route2 = true;
    sum.replica_spread = std::abs(p1->report.energy - p1b->report.energy) / std::sqrt(2.0);
    const double sd = std::max(sum.replica_spread, sum.endpoint_scatter);
    sum.path_independence = compare({r2->report.energy, sd}, {p1->report.energy, sd});
  }
  sum.clamped_steps += trunk_clamped;
  sum.steps_total = run.done;
}

}  // namespace edwards::anneal_detail
