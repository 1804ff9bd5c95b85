// Writing the anneal experiment's results: attributes, the endpoint table, the shear distribution.
#include <Eigen/Core>

#include <fmt/core.h>

#include "detail.hpp"
#include "edwards/protocols/summary.hpp"

namespace edwards::anneal_detail {

void write_results(io::trajectory_writer& out, const anneal_summary& sum, const std::vector<std::string>& frame_names) {
  // Results as attributes; the endpoint table as a dataset.
  out.set_attribute("/results", "energy_mean", sum.reference.energy_mean.value);
  out.set_attribute("/results", "energy_mean_error", sum.reference.energy_mean.error);
  out.set_attribute("/results", "energy_sd", sum.reference.energy_sd);
  out.set_attribute("/results", "energy_samples", static_cast<std::int64_t>(sum.reference.energy.size()));
  out.set_attribute("/results", "energy_autocorrelation_samples", sum.reference.autocorrelation_samples);
  out.set_attribute("/results", "T_dyn", sum.t_dyn.value);
  out.set_attribute("/results", "T_dyn_error", sum.t_dyn.error);
  out.set_attribute("/results", "blocked_tolerance", sum.parameters.blocked_tolerance);
  out.set_attribute("/results", "interrupted", static_cast<std::int64_t>(sum.interrupted));
  out.set_attribute("/results", "equilibration_E_first_half", sum.energy_a_first_half.value);
  out.set_attribute("/results", "equilibration_E_first_half_error", sum.energy_a_first_half.error);
  out.set_attribute("/results", "equilibration_E_second_half", sum.energy_a_second_half.value);
  out.set_attribute("/results", "equilibration_E_second_half_error", sum.energy_a_second_half.error);
  out.set_attribute("/results", "equilibration_E_block_over_equipartition", sum.e_block_equipartition_a);
  std::string frames;
  for (std::size_t k = 0; k < frame_names.size(); ++k) frames += (k ? "," : "") + frame_names[k];
  out.set_attribute("/results", "frames", frames);
  for (const auto& [name, rep] : {std::pair{"A", sum.at_a}, std::pair{"B", sum.at_b}}) {
    const std::string g = std::string("/results/") + name;
    out.set_attribute(g, "E", rep.energy);
    out.set_attribute(g, "E_block", rep.e_block);
    out.set_attribute(g, "max_force_ratio", rep.max_force_ratio);
    out.set_attribute(g, "unbalanced_fraction", rep.unbalanced_fraction);
  }
  Eigen::MatrixXd table(static_cast<Eigen::Index>(sum.paths.size()), 10);
  std::string names;
  for (std::size_t k = 0; k < sum.paths.size(); ++k) {
    const auto& r = sum.paths[k];
    const std::string g = "/results/paths/" + r.name;
    out.set_attribute(g, "description", r.description);
    out.set_attribute(g, "T_star_end", r.t_star_end);
    out.set_attribute(g, "E", r.report.energy);
    out.set_attribute(g, "E_before_quench", r.energy_before_quench);
    out.set_attribute(g, "E_block", r.report.e_block);
    out.set_attribute(g, "mean_contact_force", r.report.mean_contact_force);
    out.set_attribute(g, "max_force_ratio", r.report.max_force_ratio);
    out.set_attribute(g, "unbalanced_fraction", r.report.unbalanced_fraction);
    out.set_attribute(g, "coordination", r.report.mean_coordination);
    out.set_attribute(g, "coordination_without_rattlers", r.report.mean_coordination_without_rattlers);
    out.set_attribute(g, "rattlers", static_cast<std::int64_t>(r.report.rattlers));
    out.set_attribute(g, "blocked", static_cast<std::int64_t>(r.report.blocked()));
    out.set_attribute(g, "z_score", r.z_score);
    out.set_attribute(g, "percentile", r.percentile);
    out.set_attribute(g, "frame", static_cast<std::int64_t>(r.frame));
    out.set_attribute(g, "from_branch_point", static_cast<std::int64_t>(r.from_branch_point));
    out.set_attribute(g, "replica", static_cast<std::int64_t>(r.replica));
    table.row(static_cast<Eigen::Index>(k)) << r.t_star_end, r.report.energy, r.energy_before_quench, r.report.e_block,
        r.report.max_force_ratio, r.report.unbalanced_fraction, r.report.mean_coordination,
        double(r.report.blocked()), r.z_score, r.percentile;
    names += (k ? "," : "") + r.name;
  }
  out.write_dataset("/results/endpoints", table,
                    {{"columns", std::string("T_star_end,E,E_before_quench,E_block,max_force_ratio,unbalanced_fraction,"
                                             "coordination,blocked,z_score,percentile")},
                     {"rows", names}});
  const auto& te = sum.t_edw;
  out.set_attribute("/results/T_Edw", "found", static_cast<std::int64_t>(te.found));
  out.set_attribute("/results/T_Edw", "note", te.note);
  out.set_attribute("/results/T_Edw", "T_Edw", te.t_edw.value);
  out.set_attribute("/results/T_Edw", "T_Edw_error", te.t_edw.error);
  out.set_attribute("/results/T_Edw", "ratio_to_T_dyn", te.ratio.value);
  out.set_attribute("/results/T_Edw", "ratio_to_T_dyn_error", te.ratio.error);
  out.set_attribute("/results/T_Edw", "fit_intercept", te.fit.intercept);
  out.set_attribute("/results/T_Edw", "fit_slope", te.fit.slope);
  out.set_attribute("/results/T_Edw", "error_log10_from_mean", te.error_from_mean);
  out.set_attribute("/results/T_Edw", "error_log10_from_fit", te.error_from_fit);
  std::string used;
  for (std::size_t k = 0; k < te.used.size(); ++k) used += (k ? "," : "") + te.used[k];
  out.set_attribute("/results/T_Edw", "endpoints_used", used);
  const auto& tq = sum.t_edw_before_quench;
  out.set_attribute("/results/T_Edw_before_quench", "found", static_cast<std::int64_t>(tq.found));
  out.set_attribute("/results/T_Edw_before_quench", "note", tq.note);
  out.set_attribute("/results/T_Edw_before_quench", "T_star", tq.t_edw.value);
  out.set_attribute("/results/T_Edw_before_quench", "T_star_error", tq.t_edw.error);
  out.set_attribute("/results/T_Edw_before_quench", "ratio_to_T_dyn", tq.ratio.value);
  out.set_attribute("/results/T_Edw_before_quench", "ratio_to_T_dyn_error", tq.ratio.error);
  out.set_attribute("/results/T_Edw_before_quench", "fit_slope", tq.fit.slope);
  out.set_attribute("/results", "endpoint_scatter", sum.endpoint_scatter);
  out.set_attribute("/results", "replica_spread", sum.replica_spread);
  if (sum.has_route2) {
    out.set_attribute("/results/path_independence", "difference", sum.path_independence.difference);
    out.set_attribute("/results/path_independence", "error", sum.path_independence.error);
    out.set_attribute("/results/path_independence", "z", sum.path_independence.z);
    out.set_attribute("/results/path_independence", "agree", static_cast<std::int64_t>(sum.path_independence.agree));
  }
  // The shear distribution itself, for the figure: the reference run's samples, not a time series
  // of this run, so a result (trajectory_writer.hpp).
  series shear{"shear_energy", "energy", "E during shear (reference run)", {"E"}, {}, {}, {}};
  for (std::size_t k = 0; k < sum.reference.energy.size(); ++k)
    shear.append(static_cast<long long>(k), static_cast<double>(k), Eigen::RowVectorXd::Constant(1, sum.reference.energy[k]));
  if (shear.samples() > 0) out.write_result_series(shear);

}

void write_summary(const std::string& path, const anneal_summary& sum, const io::run_metadata& meta) {
  summary_writer w(meta);
  w.text("/output", sum.parameters.output).flag("/interrupted", sum.interrupted);
  w.text("/reference", sum.reference.source);
  w.quantity("/t_dyn", sum.t_dyn.value, sum.t_dyn.error, "temperature");
  w.quantity("/energy_shear", sum.reference.energy_mean.value, sum.reference.energy_mean.error, "energy");
  w.number("/energy_shear_sd", sum.reference.energy_sd);
  const auto& te = sum.t_edw;
  w.flag("/t_edw_found", te.found).text("/t_edw_note", te.note);
  w.quantity("/t_edw", te.t_edw.value, te.t_edw.error, "temperature");
  w.value_error("/t_edw_over_t_dyn", te.ratio.value, te.ratio.error);
  const auto& tq = sum.t_edw_before_quench;
  w.flag("/t_star_before_quench_found", tq.found);
  w.value_error("/t_star_before_quench", tq.t_edw.value, tq.t_edw.error);
  w.value_error("/equilibration_energy_first_half", sum.energy_a_first_half.value, sum.energy_a_first_half.error);
  w.value_error("/equilibration_energy_second_half", sum.energy_a_second_half.value, sum.energy_a_second_half.error);
  w.number("/equilibration_e_block_over_equipartition", sum.e_block_equipartition_a);
  w.number("/at_a/unbalanced_fraction", sum.at_a.unbalanced_fraction).number("/at_a/energy", sum.at_a.energy);
  w.number("/at_b/unbalanced_fraction", sum.at_b.unbalanced_fraction).number("/at_b/energy", sum.at_b.energy);
  if (sum.has_route2) {
    w.value_error("/path_independence", sum.path_independence.difference, sum.path_independence.error);
    w.number("/path_independence/z", sum.path_independence.z);
    w.flag("/path_independence/agree_2_sigma", sum.path_independence.agree);
  }
  w.number("/endpoint_scatter", sum.endpoint_scatter).number("/replica_spread", sum.replica_spread);
  for (std::size_t k = 0; k < sum.paths.size(); ++k) {
    const auto& r = sum.paths[k];
    const std::string at = fmt::format("/paths/{}", k);
    w.text(at + "/name", r.name).text(at + "/description", r.description);
    w.number(at + "/t_star_end", r.t_star_end).number(at + "/t_star_end_paper_units", w.to_paper(r.t_star_end, "temperature"));
    w.number(at + "/energy", r.report.energy).number(at + "/energy_paper_units", w.to_paper(r.report.energy, "energy"));
    w.number(at + "/energy_before_quench", r.energy_before_quench);
    w.number(at + "/z_score", r.z_score).number(at + "/percentile", r.percentile);
    w.flag(at + "/blocked", r.report.blocked()).number(at + "/max_force_ratio", r.report.max_force_ratio);
    w.number(at + "/coordination", r.report.mean_coordination);
  }
  w.integer("/steps", static_cast<std::int64_t>(sum.steps_total)).number("/seconds", sum.seconds);
  w.write(path);
}

}  // namespace edwards::anneal_detail
