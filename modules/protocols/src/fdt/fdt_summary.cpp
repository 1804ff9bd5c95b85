// fdt's summary, as summary.json (docs/reference/summary.md) and as the text `fdt` and `pool`
// print: per force and species the T_dyn of the fixed late window (the headline) and of the
// automatic window, the species ratio, the force ratios, T_kin, <E> and the pressure during
// shear, in reduced and in the paper's units. The numbers are computed by the same calls as the
// /results attributes (fdt_results.cpp), so the three agree.
#include <algorithm>

#include <fmt/core.h>

#include "edwards/core/units.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/summary.hpp"

namespace edwards {

namespace {

// Per force: the analysis of every species (and, with two axes, of every species per axis).
void write_force(summary_writer& w, const std::string& at, const fdt_force_result& fr,
                 const std::vector<std::string>& species) {
  w.number(at + "/force", fr.force).number(at + "/force_paper_units", w.to_paper(fr.force, "force"));
  w.integer(at + "/realisations", fr.fdt.realisations);
  w.integer(at + "/trajectories", fr.by_trajectory ? fr.by_trajectory->groups : fr.fdt.groups);
  w.text(at + "/error_over", !fr.fdt.error_over_groups ? "origins" : fr.groups_are_runs() ? "runs" : "trajectories");
  // pool: the runs that ran this force (the groups when there are 4 or more).
  if (fr.pooled_runs > 0) w.integer(at + "/runs", static_cast<std::int64_t>(fr.pooled_runs));
  for (std::size_t c = 0; c < fr.fdt.components.size(); ++c) {
    const auto& comp = fr.fdt.components[c];
    const std::string sp = at + "/species/" + comp.name;
    w.quantity(sp + "/t_dyn", comp.temperature.value, comp.temperature.error, "temperature");
    w.number(sp + "/t_dyn_error_origins", comp.error_by_realisation);
    w.number(sp + "/t_dyn_error_trajectories",
             fr.by_trajectory ? fr.by_trajectory->components[c].error_by_group : comp.error_by_group);
    if (fr.groups_are_runs()) w.number(sp + "/t_dyn_error_runs", comp.error_by_group);
    w.number(sp + "/window/t_min", comp.window.t_min).number(sp + "/window/t_max", comp.window.t_max);
    w.quantity(sp + "/t_dyn_auto", comp.automatic_temperature.value, comp.automatic_temperature.error, "temperature");
    w.number(sp + "/t_dyn_auto_window/t_min", comp.automatic_window.t_min);
    w.number(sp + "/t_dyn_auto_window/t_max", comp.automatic_window.t_max);
    w.flag(sp + "/window_consistent", comp.window_consistent);
    const auto put_scatter = [&](const std::string& key, const std::vector<fdt_result>& alone) {
      if (alone.empty()) return;
      const auto sc = scatter_of(alone, c);
      w.integer(sp + "/" + key + "/count", static_cast<std::int64_t>(sc.count));
      w.number(sp + "/" + key + "/scatter", sc.scatter);
      w.number(sp + "/" + key + "/rms_error", sc.rms_error);
    };
    put_scatter("trajectory_scatter", fr.trajectories);
    put_scatter("run_scatter", fr.runs);
  }
  if (fr.fdt.components.size() >= 2) {
    const auto& a = fr.fdt.components[0];
    const auto& b = fr.fdt.components[1];
    const auto r = fr.fdt.temperature_ratio(a.name, b.name);
    const auto ra = jackknife_ratio(a.automatic_temperature, b.automatic_temperature);
    w.text(at + "/species_ratio_of", a.name + " / " + b.name);
    w.value_error(at + "/species_ratio", r.value, r.error);
    w.value_error(at + "/species_ratio_auto", ra.value, ra.error);
    if (fr.by_trajectory) {
      const auto rt = fr.by_trajectory->temperature_ratio(a.name, b.name);
      w.value_error(at + "/species_ratio_by_trajectory", rt.value, rt.error);
    }
  }
  // Two axes: the species ratio along each axis alone, and the isotropy test T_z / T_x.
  const auto axes = analyse_axes(fr, species);
  for (const auto& [axis, r] : axes.species_ratio) w.value_error(at + "/species_ratio_by_axis/" + axis, r.value, r.error);
  for (const auto& c : axes.isotropy) {
    w.value_error(at + "/isotropy/" + c.species + "/t_z_over_t_x", c.ratio, c.ratio_error);
    w.number(at + "/isotropy/" + c.species + "/z", c.z);
    w.flag(at + "/isotropy/" + c.species + "/agree_2_sigma", c.agree);
  }
}

}  // namespace

void write_fdt_summary(const std::string& path, const fdt_summary& s, const fdt_parameters& p,
                       const io::run_metadata& meta) {
  summary_writer w(meta);
  w.text("/output", p.output).text("/axes", axes_name(p.axes));
  w.flag("/interrupted", s.interrupted);
  w.integer("/trajectories", static_cast<std::int64_t>(s.trajectories));
  w.integer("/steps", static_cast<std::int64_t>(s.steps_total)).number("/dt", s.dt).number("/seconds", s.seconds);
  for (std::size_t k = 0; k < s.species.size(); ++k) w.text(fmt::format("/species/{}", k), s.species[k]);
  // The headline: the first force (anneal and population read its T_dyn), per species.
  w.integer("/headline_force", 0);
  for (std::size_t j = 0; j < s.per_force.size(); ++j) write_force(w, fmt::format("/forces/{}", j), s.per_force[j], s.species);
  if (!s.per_force.empty()) {
    const auto& f0 = s.per_force.front();
    for (const auto& comp : f0.fdt.components) {
      w.quantity_in("/t_dyn", comp.name, comp.temperature.value, comp.temperature.error, "temperature");
      w.quantity_in("/t_dyn_auto", comp.name, comp.automatic_temperature.value, comp.automatic_temperature.error,
                    "temperature");
    }
    if (f0.fdt.components.size() >= 2) {
      const auto& a = f0.fdt.components[0];
      const auto& b = f0.fdt.components[1];
      const auto r = f0.fdt.temperature_ratio(a.name, b.name);
      const auto ra = jackknife_ratio(a.automatic_temperature, b.automatic_temperature);
      w.value_error("/species_ratio", r.value, r.error).value_error("/species_ratio_auto", ra.value, ra.error);
    }
  }
  // Neighbouring forces, as in /results/force_ratio_f<a>_f<a+1>.
  for (std::size_t a = 0; a + 1 < s.per_force.size(); ++a) {
    const std::string at = fmt::format("/force_ratios/{}", a);
    w.integer(at + "/force_a", static_cast<std::int64_t>(a)).integer(at + "/force_b", static_cast<std::int64_t>(a + 1));
    for (const auto& comp : s.per_force[a].fdt.components) {
      const auto cmp = compare_temperatures(comp, s.per_force[a + 1].fdt.component(comp.name));
      w.value_error(at + "/species/" + comp.name, cmp.ratio.value, cmp.ratio.error);
      w.number(at + "/species/" + comp.name + "/z", cmp.difference.z);
      w.flag(at + "/species/" + comp.name + "/agree_2_sigma", cmp.difference.agree);
    }
  }
  for (std::size_t k = 0; k < s.species.size() && k < s.kinetic_temperature_x.size(); ++k) {
    w.quantity_in("/t_kin_x", s.species[k], s.kinetic_temperature_x[k], s.kinetic_temperature_x_error[k], "temperature");
    w.number("/t_kin_3d/" + s.species[k], s.kinetic_temperature_3d[k]);
  }
  w.quantity("/energy_shear", s.energy_mean, s.energy_error, "energy");
  w.number("/energy_shear_sd", s.energy_sd);
  w.value_error("/pressure_during_shear", s.pressure, s.pressure_error);
  const double mpa = meta.units.pressure_pa() / 1e6;
  w.value_error("/pressure_during_shear_mpa", s.pressure * mpa, s.pressure_error * mpa);
  w.write(path);
}

std::string format_summary(const fdt_summary& s) {
  const unit_system paper = unit_system::paper();
  const auto tp = [&](double v) { return unit_system::convert(v, "temperature", unit_system{}, paper); };
  const auto fp = [&](double v) { return unit_system::convert(v, "force", unit_system{}, paper); };
  std::string t = s.runs > 0 ? fmt::format("pool: {} fdt runs, {} trajectories (dt = {:.4g})\n", s.runs, s.trajectories, s.dt)
                             : fmt::format("fdt: {} steps (dt = {:.4g}), {} trajectories, in {:.1f} s{}\n", s.steps_total,
                                           s.dt, s.trajectories, s.seconds, s.interrupted ? " (interrupted)" : "");
  // Runs that differ in their forces: how many runs (and trajectories) each force pooled.
  if (std::any_of(s.per_force.begin(), s.per_force.end(), [&](const auto& pf) { return pf.pooled_runs != s.runs; })) {
    t += "  forces pooled over the runs that ran them:";
    for (const auto& pf : s.per_force)
      t += fmt::format(" f = {:.3g} {} runs ({} trajectories){}", pf.force, pf.pooled_runs,
                       pf.by_trajectory ? pf.by_trajectory->groups : pf.fdt.groups, &pf == &s.per_force.back() ? "" : ",");
    t += "\n";
  }
  t += fmt::format("  <E> during shear {:.4e} (sd {:.2e}; paper units {:.4e}), pressure {:.4e} G\n", s.energy_mean,
                   s.energy_sd, unit_system::convert(s.energy_mean, "energy", unit_system{}, paper), s.pressure);
  t += "  reduced units R_u = R1 (0.105 mm) | paper units R_u = R1 + R2 (0.18 mm); T_dyn over the fixed late window,\n"
       "  T_auto over the automatic window (fdt_analyzer.hpp)\n";
  t += fmt::format("  {:>9} {:>7} {:>11} {:>9} {:>11} {:>9} | {:>9} {:>11} {:>9} | {:>10} {:>8}\n", "f", "species",
                   "T_dyn", "error", "T_auto", "error", "f", "T_dyn", "error", "T_kin,x", "T/T_kin");
  for (const auto& pf : s.per_force)
    for (std::size_t c = 0; c < pf.fdt.components.size(); ++c) {
      const auto& comp = pf.fdt.components[c];
      // Components beyond the species are the species per axis (two axes), in the species' order.
      const auto n_species = std::max<std::size_t>(1, s.species.size());
      const double tk = c % n_species < s.kinetic_temperature_x.size() ? s.kinetic_temperature_x[c % n_species] : 0.0;
      t += fmt::format("  {:>9.3g} {:>7} {:>11.4e} {:>9.2e} {:>11.4e} {:>9.2e} | {:>9.3g} {:>11.4e} {:>9.2e} | {:>10.3e} "
                       "{:>8.1f}{}\n",
                       pf.force, comp.name, comp.temperature.value, comp.temperature.error,
                       comp.automatic_temperature.value, comp.automatic_temperature.error, fp(pf.force),
                       tp(comp.temperature.value), tp(comp.temperature.error), tk,
                       tk > 0 ? comp.temperature.value / tk : 0.0, comp.window_consistent ? "" : " (windows differ)");
    }
  for (const auto& pf : s.per_force)
    if (pf.fdt.components.size() >= 2) {
      const auto& a = pf.fdt.components[0];
      const auto& b = pf.fdt.components[1];
      const auto r = pf.fdt.temperature_ratio(a.name, b.name);
      const auto ra = jackknife_ratio(a.automatic_temperature, b.automatic_temperature);
      t += fmt::format("  f = {:.3g} (paper {:.3g}): T_{} / T_{} = {:.3f} +- {:.3f} (automatic window {:.3f} +- {:.3f}); "
                       "errors over {}\n",
                       pf.force, fp(pf.force), a.name, b.name, r.value, r.error, ra.value, ra.error,
                       !pf.fdt.error_over_groups ? fmt::format("{} origins", pf.fdt.realisations)
                       : pf.groups_are_runs()      ? fmt::format("{} runs", pf.fdt.groups)
                       : pf.pooled_runs > 0        ? fmt::format("{} trajectories of {} runs", pf.fdt.groups, pf.pooled_runs)
                                                 : fmt::format("{} trajectories", pf.fdt.groups));
      if (pf.by_trajectory) {
        const auto rt = pf.by_trajectory->temperature_ratio(a.name, b.name);
        t += fmt::format("    over {} trajectories instead: {:.3f} +- {:.3f}; T_dyn error by runs / by trajectories:",
                         pf.by_trajectory->groups, rt.value, rt.error);
        for (std::size_t c = 0; c < pf.fdt.components.size(); ++c)
          t += fmt::format(" {} {:.2f}", pf.fdt.components[c].name,
                           pf.fdt.components[c].temperature.error / pf.by_trajectory->components[c].temperature.error);
        t += "\n";
      }
      const auto scatter_lines = [&](const std::vector<fdt_result>& alone, const char* what) {
        for (std::size_t c = 0; c < pf.fdt.components.size() && !alone.empty(); ++c) {
          const auto sc = scatter_of(alone, c);
          t += fmt::format("    {}: {} {} alone: scatter of T_dyn {:.3e}, rms jackknife error {:.3e} (ratio {:.2f})\n",
                           pf.fdt.components[c].name, sc.count, what, sc.scatter, sc.rms_error,
                           sc.rms_error > 0 ? sc.scatter / sc.rms_error : 0.0);
        }
      };
      scatter_lines(pf.trajectories, "trajectories");
      scatter_lines(pf.runs, "runs");
      const auto axes = analyse_axes(pf, s.species);
      if (!axes.species_ratio.empty()) {
        t += "    each axis alone: species ratio";
        for (const auto& [axis, ra_axis] : axes.species_ratio)
          t += fmt::format(" {} {:.3f} +- {:.3f}", axis, ra_axis.value, ra_axis.error);
        t += "; isotropy T_z / T_x:";
        for (const auto& c : axes.isotropy)
          t += fmt::format(" {} {:.3f} +- {:.3f} ({})", c.species, c.ratio, c.ratio_error, c.agree ? "agree" : "differ");
        t += "\n";
      }
    }
  for (std::size_t a = 0; a + 1 < s.per_force.size(); ++a)
    for (std::size_t c = 0; c < s.per_force[a].fdt.components.size(); ++c) {
      const auto cmp = compare_temperatures(s.per_force[a].fdt.components[c], s.per_force[a + 1].fdt.components[c]);
      t += fmt::format("  {}: T(f={:.3g}) / T(f={:.3g}) = {:.3f} +- {:.3f} ({})\n", s.per_force[a].fdt.components[c].name,
                       s.per_force[a].force, s.per_force[a + 1].force, cmp.ratio.value, cmp.ratio.error,
                       cmp.difference.agree ? "agree" : "differ");
    }
  return t;
}

}  // namespace edwards
