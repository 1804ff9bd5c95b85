// The printed summary of the anneal experiment.
#include <fmt/core.h>

#include "edwards/protocols/anneal.hpp"

namespace edwards {

std::string format_summary(const anneal_summary& s) {
  const auto& ref = s.reference;
  std::string t = fmt::format("anneal: {} grains, {} steps in {:.1f} s ({} clamped by the curvature bound){}\n",
                              s.grains, s.steps_total, s.seconds, s.clamped_steps,
                              s.interrupted ? " (interrupted)" : "");
  t += fmt::format("  shear: <E> = {:.5e} +- {:.2e} (batch means, {} batches), sd {:.3e}, {} samples, tau_int {:.1f} samples{}\n",
                   ref.energy_mean.value, ref.energy_mean.error, ref.batches, ref.energy_sd, ref.energy.size(),
                   ref.autocorrelation_samples, ref.source.empty() ? "" : ", " + ref.source);
  t += fmt::format("  T_dyn = {:.4e} +- {:.2e}", s.t_dyn.value, s.t_dyn.error);
  for (const auto& [name, e] : ref.t_dyn_species) t += fmt::format("  [{} {:.4e} +- {:.2e}]", name, e.value, e.error);
  t += "\n";
  t += fmt::format("  A: <E> first half {:.5e} +- {:.1e}, second half {:.5e} +- {:.1e}; <E_block> / (3N/2 T_aux) = {:.3f}\n",
                   s.energy_a_first_half.value, s.energy_a_first_half.error, s.energy_a_second_half.value,
                   s.energy_a_second_half.error, s.e_block_equipartition_a);
  const double f2 = s.at_a.mean_contact_force * s.at_a.mean_contact_force;
  t += fmt::format("  A: <f> = {:.4e}, T_aux_A / <f>^2 = {:.3e}, T*_A / <E> = {:.3e}\n", s.at_a.mean_contact_force,
                   f2 > 0 ? s.parameters.t_aux_a / f2 : 0.0,
                   ref.energy_mean.value > 0 ? s.parameters.t_star_a / ref.energy_mean.value : 0.0);
  t += fmt::format("  B: E {:.5e}, E_block {:.3e} ((3N/2) T_aux_B = {:.3e}), max|F_a|/<f> {:.3e}, unbalanced {:.3f}\n",
                   s.at_b.energy, s.at_b.e_block, 1.5 * static_cast<double>(s.grains) * s.parameters.t_aux_b,
                   s.at_b.max_force_ratio, s.at_b.unbalanced_fraction);
  t += fmt::format("  {:>7} {:>11} {:>12} {:>12} {:>11} {:>7} {:>6} {:>6} {:>8} {:>7} {:>5}\n", "path", "T*_end", "E_final",
                   "E_pre-quench", "max|F|/<f>", "unbal", "z", "z_nr", "z-score", "pctile", "block");
  for (const auto& r : s.paths)
    t += fmt::format("  {:>7} {:>11.4e} {:>12.5e} {:>12.5e} {:>11.3e} {:>7.4f} {:>6.3f} {:>6.3f} {:>8.2f} {:>7.1f} {:>5}\n",
                     r.name, r.t_star_end, r.report.energy, r.energy_before_quench, r.report.max_force_ratio,
                     r.report.unbalanced_fraction, r.report.mean_coordination,
                     r.report.mean_coordination_without_rattlers, r.z_score, r.percentile,
                     r.report.blocked() ? "yes" : "NO");
  if (!s.paths.empty())
    t += fmt::format("  blocked: max|F_a|/<f> <= {:g}; z-score = (E - <E>) / sd of E during shear; pctile = % of shear "
                     "samples below E\n",
                     s.paths.front().report.tolerance);
  const auto& te = s.t_edw;
  if (te.t_edw.value > 0.0)
    t += fmt::format("  T_Edw = {:.4e} +- {:.2e} ({}; fit over {} endpoints, slope dE/dlog10 T* = {:.3e}; log10 error "
                     "{:.3f} from <E>, {:.3f} from the fit)\n  T_Edw / T_dyn = {:.3f} +- {:.3f}\n",
                     te.t_edw.value, te.t_edw.error, te.note, te.used.size(), te.fit.slope, te.error_from_mean,
                     te.error_from_fit, te.ratio.value, te.ratio.error);
  else
    t += fmt::format("  T_Edw not determined: {}\n", te.note.empty() ? "no scan" : te.note);
  const auto& tq = s.t_edw_before_quench;
  if (tq.t_edw.value > 0.0)
    t += fmt::format("  diagnostic, E before the quench (not blocked states): <E> reached at T* = {:.4e} +- {:.2e} ({}), "
                     "ratio to T_dyn {:.3f} +- {:.3f}\n",
                     tq.t_edw.value, tq.t_edw.error, tq.note, tq.ratio.value, tq.ratio.error);
  else if (!tq.note.empty())
    t += fmt::format("  diagnostic, E before the quench: {}\n", tq.note);
  t += fmt::format("  scatter of final E about a line in log T* (endpoints from B): {:.3e}\n", s.endpoint_scatter);
  if (s.has_route2)
    t += fmt::format("  path independence: E(route2) - E(path1) = {:.3e} +- {:.3e} (z = {:.2f}, {}); spread of one "
                     "route from path1 and its replica: {:.3e}; difference / sd of E during shear = {:.3f}\n",
                     s.path_independence.difference, s.path_independence.error, s.path_independence.z,
                     s.path_independence.agree ? "agree" : "differ", s.replica_spread,
                     ref.energy_sd > 0 ? s.path_independence.difference / ref.energy_sd : 0.0);
  return t;
}

}  // namespace edwards
