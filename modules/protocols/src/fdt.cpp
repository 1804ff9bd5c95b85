#include "edwards/protocols/fdt.hpp"

#include <cmath>

#include <fmt/core.h>

#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/kinetic_temperature.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/observables/response.hpp"
#include "edwards/protocols/parameters.hpp"
#include "edwards/protocols/series_tools.hpp"
#include "edwards/protocols/sheared_system.hpp"

namespace edwards {

void fdt_parameters::validate() const {
  contact.validate();
  require_range("shear_rate", shear_rate, shear_rate > 0.0 && std::isfinite(shear_rate), "> 0");
  require_range("dt", dt, dt >= 0.0, ">= 0 (0: automatic)");
  require_range("transient_strain", transient_strain, transient_strain >= 0.0, ">= 0");
  require_range("origins", static_cast<double>(origins), origins >= 2, ">= 2 (the error bars are jackknifed over origins)");
  require_range("window_strain", window_strain, window_strain > 0.0, "> 0");
  require_range("lags", static_cast<double>(lags), lags >= 8, ">= 8");
  if (forces.empty()) throw std::invalid_argument("forces: empty; accepted: one or more amplitudes f > 0");
  for (double f : forces) require_range("forces", f, f > 0.0 && std::isfinite(f), "> 0");
  fdt_analyzer{analysis};  // validates the analysis options
}

namespace {

// Per force: the observables of its perturbed branches (and, for twins, of the unperturbed run).
struct force_channel {
  double force;
  msd displacement;
  response perturbed;
  response unperturbed;  // twin runs only: same signs, measured on the unforced trajectory
};

}  // namespace

fdt_summary run_fdt(const io::loaded_packing& start, const fdt_parameters& p, io::run_metadata meta) {
  p.validate();
  const double dt = choose_time_step(p.dt, start.state, start.box, p.contact);
  const auto steps_for = [&](double strain) {
    return static_cast<std::uint64_t>(std::ceil(strain / (p.shear_rate * dt)));
  };
  const std::uint64_t interval = std::max<std::uint64_t>(1, steps_for(p.window_strain) / p.lags);
  const std::uint64_t window = interval * p.lags;
  const std::uint64_t transient = steps_for(p.transient_strain);
  const std::uint64_t total = transient + p.origins * window * (p.forces.size() + 1);

  meta.subcommand = "fdt";
  meta.seed = p.seed;
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", dt).set("transient_steps", static_cast<std::int64_t>(transient));
  meta.set("origins", static_cast<std::int64_t>(p.origins)).set("window_steps", static_cast<std::int64_t>(window));
  meta.set("sample_interval", static_cast<std::int64_t>(interval)).set("lags", static_cast<std::int64_t>(p.lags));
  meta.set("twin", static_cast<std::int64_t>(p.twin)).set("einstein_factor", p.analysis.einstein_factor);
  for (std::size_t j = 0; j < p.forces.size(); ++j) meta.set(fmt::format("force_{}", j), p.forces[j]);

  fdt_summary sum;
  sum.dt = dt;
  for (const auto& s : start.state.species_table) sum.species.push_back(s.name);

  with_contact_law(p.contact, [&](auto law) {
    lees_edwards_box box = start.box;
    box.set_shear_rate(p.shear_rate);
    auto md = make_sheared_dynamics(start.state, box, law, dt);
    md.set_clock(start.step, start.time);
    md.state().v.setZero();
    md.state().w.setZero();
    md.impose_streaming_profile();
    md.compute_forces();

    io::trajectory_writer out(p.output, meta);
    out.append(md.state(), md.box(), md.step_count(), md.time());

    run_control::install_signal_handlers();
    run_control::options copt = p.control;
    copt.label = "fdt";
    run_control control(copt, 0, total);
    std::uint64_t done = 0;
    auto advance = [&](auto& dyn) {
      dyn.step();
      control.report(++done, dyn.box().strain());
      return !run_control::stop_requested();
    };

    bool running = true;
    for (std::uint64_t s = 0; s < transient && running; ++s) running = advance(md);

    observable_set background;
    background.add(energy{});
    background.add(kinetic_temperature{});
    background.add(pressure_tensor{});
    msd twin_msd(interval, p.lags);
    std::vector<force_channel> channels;
    for (double f : p.forces)
      channels.push_back({f, msd(interval, p.lags), response(f, p.seed, interval, p.lags),
                          response(f, p.seed, interval, p.lags)});

    std::size_t completed = 0;
    for (std::size_t k = 0; k < p.origins && running; ++k) {
      const auto origin = observe(md);
      if (p.twin) twin_msd.add_origin(origin);
      for (auto& c : channels) {
        auto branch = md;
        c.displacement.add_origin(observe(branch));
        const auto index = c.perturbed.add_origin(observe(branch));
        if (p.twin) c.unperturbed.add_origin(origin);
        // The force acts from t_w: it is in the forces of the first half-kick already.
        perturbation_of(branch).set(c.force, 0, c.perturbed.signs(index), branch.step_count());
        branch.compute_forces();
        for (std::uint64_t s = 1; s <= window && running; ++s) {
          running = advance(branch);
          if (s % interval == 0) {
            const auto o = observe(branch);
            c.displacement.sample(o);
            c.perturbed.sample(o);
          }
        }
      }
      for (std::uint64_t s = 1; s <= window && running; ++s) {
        running = advance(md);
        if (s % interval == 0) {
          const auto o = observe(md);
          background.sample(o);
          if (p.twin) {
            twin_msd.sample(o);
            for (auto& c : channels) c.unperturbed.sample(o);
          }
        }
      }
      if (running) ++completed;
      out.append(md.state(), md.box(), md.step_count(), md.time());
    }
    sum.interrupted = !running;
    sum.steps_total = done;

    // Keep only complete origins: an interrupted window has fewer lags than the others.
    for (const auto& s : background.result()) out.write_series(s);
    for (std::size_t j = 0; j < channels.size(); ++j) {
      const auto& c = channels[j];
      const std::string prefix = fmt::format("f{}_", j);
      for (auto s : c.displacement.result()) out.write_series(renamed(std::move(s), prefix));
      for (auto s : c.perturbed.result()) out.write_series(renamed(std::move(s), prefix));
      if (p.twin)
        for (auto s : c.unperturbed.result()) out.write_series(renamed(std::move(s), prefix + "unperturbed_"));
    }
    if (p.twin)
      for (auto s : twin_msd.result()) out.write_series(renamed(std::move(s), "twin_"));
    out.flush();

    if (completed >= 2) {
      const fdt_analyzer analyzer(p.analysis);
      for (std::size_t j = 0; j < channels.size(); ++j) {
        const auto& c = channels[j];
        fdt_data data;
        const auto lags = c.perturbed.lag_times();
        const auto rows = static_cast<Eigen::Index>(completed);
        const auto cols = static_cast<Eigen::Index>(std::min(lags.size(), c.perturbed.common_lags()));
        data.lag.assign(lags.begin(), lags.begin() + cols);
        for (std::size_t s = 0; s < sum.species.size(); ++s) {
          Eigen::MatrixXd b = p.twin ? twin_msd.realisations(s) : c.displacement.realisations(s);
          Eigen::MatrixXd chi = c.perturbed.realisations(s);
          if (p.twin) chi -= c.unperturbed.realisations(s);
          data.components.push_back({sum.species[s], b.topLeftCorner(rows, cols), chi.topLeftCorner(rows, cols)});
        }
        auto result = analyzer.analyze(data);
        for (auto s : result.to_series()) out.write_series(renamed(std::move(s), fmt::format("f{}_", j)));
        for (const auto& comp : result.components) {
          const auto group = fmt::format("/results/f{}/{}", j, comp.name);
          out.set_attribute(group, "force", c.force);
          out.set_attribute(group, "T_dyn", comp.temperature.value);
          out.set_attribute(group, "T_dyn_error", comp.temperature.error);
        }
        out.set_attribute(fmt::format("/results/f{}", j), "force", c.force);
        if (result.components.size() >= 2) {
          const auto r = result.temperature_ratio(result.components[0].name, result.components[1].name);
          out.set_attribute(fmt::format("/results/f{}", j), "species_ratio", r.value);
          out.set_attribute(fmt::format("/results/f{}", j), "species_ratio_error", r.error);
        }
        sum.per_force.push_back({c.force, std::move(result)});
      }
    }
    const auto bg = background.result();
    const auto& tx = find_series(bg, "kinetic_temperature_x");
    const auto& t3 = find_series(bg, "kinetic_temperature_3d");
    for (Eigen::Index s = 0; s < tx.values.cols(); ++s) {
      sum.kinetic_temperature_x.push_back(column_mean(tx, s, 0.0).first);
      sum.kinetic_temperature_3d.push_back(column_mean(t3, s, 0.0).first);
    }
    const auto& en = find_series(bg, "energy");
    std::tie(sum.energy_mean, sum.energy_sd) = column_mean(en, column_index(en, "E"), 0.0);
    const auto& pt = find_series(bg, "pressure_tensor");
    sum.pressure = column_mean(pt, column_index(pt, "pressure"), 0.0).first;
    for (std::size_t a = 0; a + 1 < sum.per_force.size(); ++a)
      for (const auto& comp : sum.per_force[a].fdt.components) {
        const auto cmp = compare_temperatures(comp, sum.per_force[a + 1].fdt.component(comp.name));
        const auto group = fmt::format("/results/force_ratio_f{}_f{}/{}", a, a + 1, comp.name);
        out.set_attribute(group, "ratio", cmp.ratio.value);
        out.set_attribute(group, "ratio_error", cmp.ratio.error);
        out.set_attribute(group, "z", cmp.difference.z);
      }
    for (std::size_t sp = 0; sp < sum.species.size(); ++sp) {
      out.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_x", sum.kinetic_temperature_x[sp]);
      out.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_3d", sum.kinetic_temperature_3d[sp]);
    }
    out.set_attribute("/results", "energy_mean", sum.energy_mean);
    out.set_attribute("/results", "energy_sd", sum.energy_sd);
    out.set_attribute("/results", "pressure", sum.pressure);
    out.set_attribute("/results", "interrupted", static_cast<std::int64_t>(sum.interrupted));
    out.set_attribute("/results", "completed_origins", static_cast<std::int64_t>(completed));
    sum.seconds = control.elapsed_seconds();
    out.close();
    return 0;
  });
  return sum;
}

std::string format_summary(const fdt_summary& s) {
  std::string t = fmt::format("fdt: {} steps (dt = {:.4g}) in {:.1f} s{}\n", s.steps_total, s.dt, s.seconds,
                              s.interrupted ? " (interrupted)" : "");
  t += fmt::format("  <E> during shear {:.4e} (sd {:.2e}), pressure {:.4e}\n", s.energy_mean, s.energy_sd, s.pressure);
  t += fmt::format("  {:>10} {:>8} {:>12} {:>10} {:>12} {:>12} {:>12}\n", "f", "species", "T_dyn", "error",
                   "T_short", "T_kin,x", "T_dyn/T_kin");
  for (const auto& pf : s.per_force)
    for (std::size_t c = 0; c < pf.fdt.components.size(); ++c) {
      const auto& comp = pf.fdt.components[c];
      const double tk = c < s.kinetic_temperature_x.size() ? s.kinetic_temperature_x[c] : 0.0;
      t += fmt::format("  {:>10.3g} {:>8} {:>12.4e} {:>10.2e} {:>12.4e} {:>12.4e} {:>12.1f}\n", pf.force, comp.name,
                       comp.temperature.value, comp.temperature.error, comp.short_time_temperature.value, tk,
                       tk > 0 ? comp.temperature.value / tk : 0.0);
    }
  for (const auto& pf : s.per_force)
    if (pf.fdt.components.size() >= 2) {
      const auto r = pf.fdt.temperature_ratio(pf.fdt.components[0].name, pf.fdt.components[1].name);
      t += fmt::format("  f = {:.3g}: T_{} / T_{} = {:.3f} +- {:.3f}\n", pf.force, pf.fdt.components[0].name,
                       pf.fdt.components[1].name, r.value, r.error);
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
