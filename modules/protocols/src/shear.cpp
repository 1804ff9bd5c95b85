#include "edwards/protocols/shear.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/kinetic_temperature.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/observables/velocity_profile.hpp"
#include "edwards/protocols/parameters.hpp"
#include "edwards/protocols/series_tools.hpp"
#include "edwards/protocols/sheared_system.hpp"

namespace edwards {

void shear_parameters::validate() const {
  contact.validate();
  require_range("shear_rate", shear_rate, shear_rate >= 0.0 && std::isfinite(shear_rate), ">= 0");
  require_range("strain", strain, strain > 0.0 || steps > 0, "> 0 (or give steps)");
  require_range("dt", dt, dt >= 0.0, ">= 0 (0: automatic)");
  require_range("profile_bins", static_cast<double>(profile_bins), profile_bins >= 2 && profile_bins <= 1000,
                "[2, 1000]");
  require_range("transient_fraction", transient_fraction, transient_fraction >= 0.0 && transient_fraction < 1.0,
                "[0, 1)");
  if (steps == 0 && shear_rate == 0.0)
    throw std::invalid_argument("shear: with shear_rate = 0 the run length must be given as steps (accepted: steps > 0)");
}

std::uint64_t shear_steps(const shear_parameters& p, double dt) {
  if (p.steps > 0) return p.steps;
  return static_cast<std::uint64_t>(std::ceil(p.strain / (p.shear_rate * dt)));
}


shear_summary run_shear(const io::loaded_packing& start, const shear_parameters& p, io::run_metadata meta) {
  p.validate();
  const double dt = choose_time_step(p.dt, start.state, start.box, p.contact);
  const std::uint64_t steps = shear_steps(p, dt);
  const std::uint64_t every = p.sample_every > 0 ? p.sample_every : std::max<std::uint64_t>(1, steps / 2000);
  meta.subcommand = "shear";
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", dt).set("steps", static_cast<std::int64_t>(steps));
  meta.set("sample_every", static_cast<std::int64_t>(every)).set("strain_start", start.box.strain());

  return with_contact_law(p.contact, [&](auto law) {
    lees_edwards_box box = start.box;
    box.set_shear_rate(p.shear_rate);
    auto md = make_sheared_dynamics(start.state, box, law, dt);
    md.set_clock(start.step, start.time);
    if (!p.keep_velocities) {
      md.state().v.setZero();
      md.state().w.setZero();
      md.impose_streaming_profile();
      md.compute_forces();
    }
    observable_set obs;
    obs.add(energy{});
    obs.add(pressure_tensor{});
    obs.add(kinetic_temperature{});
    obs.add(coordination{});
    obs.add(velocity_profile{p.profile_bins});

    io::trajectory_writer out(p.output, meta);
    out.append(md.state(), md.box(), md.step_count(), md.time());
    auto write_results = [&] {
      for (const auto& s : obs.result()) out.write_series(s);
      out.flush();
    };

    run_control::install_signal_handlers();
    run_control::options copt = p.control;
    copt.label = "shear";
    run_control control(copt, md.step_count(), md.step_count() + steps);
    shear_summary sum;
    const std::uint64_t last = md.step_count() + steps;
    obs.sample(observe(md));
    while (md.step_count() < last) {
      md.step();
      if (md.step_count() % every == 0) obs.sample(observe(md));
      if (p.frame_every > 0 && md.step_count() % p.frame_every == 0)
        out.append(md.state(), md.box(), md.step_count(), md.time());
      control.report(md.step_count(), md.box().strain());
      if (control.checkpoint_due(md.step_count())) {
        write_results();
        control.checkpoint_written(md.step_count());
      }
      if (run_control::stop_requested()) {
        spdlog::warn("shear: signal received at step {}: writing the results so far to {} and stopping",
                     md.step_count(), p.output);
        sum.interrupted = true;
        break;
      }
    }
    if (p.frame_every == 0 || md.step_count() % p.frame_every != 0)
      out.append(md.state(), md.box(), md.step_count(), md.time());
    write_results();

    const auto results = obs.result();
    sum.steps = md.step_count() - start.step;
    sum.dt = dt;
    sum.strain = md.box().strain() - start.box.strain();
    const auto& pt = find_series(results, "pressure_tensor");
    std::tie(sum.pressure, sum.pressure_sd) = column_mean(pt, column_index(pt, "pressure"), p.transient_fraction);
    sum.shear_stress = -column_mean(pt, column_index(pt, "yz"), p.transient_fraction).first;
    sum.stress_ratio = sum.pressure > 0.0 ? sum.shear_stress / sum.pressure : 0.0;
    const auto& en = find_series(results, "energy");
    std::tie(sum.energy, sum.energy_sd) = column_mean(en, column_index(en, "E"), p.transient_fraction);
    const auto& co = find_series(results, "coordination");
    sum.coordination = column_mean(co, 0, p.transient_fraction).first;
    const auto& tk = find_series(results, "kinetic_temperature_x");
    for (std::size_t k = 0; k < tk.columns.size(); ++k)
      sum.kinetic_temperature_x.push_back(
          {tk.columns[k], column_mean(tk, static_cast<Eigen::Index>(k), p.transient_fraction).first});
    const auto* vp = obs.find<velocity_profile>();
    if (vp) {
      const auto fit = vp->fit();
      sum.profile_shear_rate = fit.slope;
      sum.profile_rms_deviation = p.shear_rate > 0.0 ? fit.rms_deviation / (p.shear_rate * md.box().length()) : 0.0;
    }
    sum.steps_per_second = static_cast<double>(sum.steps) / std::max(1e-9, control.elapsed_seconds());
    out.set_attribute("/results", "pressure", sum.pressure);
    out.set_attribute("/results", "shear_stress", sum.shear_stress);
    out.set_attribute("/results", "energy_mean", sum.energy);
    out.set_attribute("/results", "energy_sd", sum.energy_sd);
    out.set_attribute("/results", "coordination", sum.coordination);
    out.set_attribute("/results", "interrupted", static_cast<std::int64_t>(sum.interrupted));
    out.close();
    return sum;
  });
}

std::string format_summary(const shear_summary& s) {
  std::string t = fmt::format(
      "shear: {} steps (dt = {:.4g}), strain {:.4f}{}\n"
      "  pressure        {:.4e} +- {:.2e} (sd)\n"
      "  shear stress    {:.4e}   stress ratio {:.4f}\n"
      "  elastic energy  {:.4e} +- {:.2e} (sd)\n"
      "  coordination    {:.3f}\n"
      "  profile         shear rate {:.4e}, rms deviation from linear {:.3f} of rate L\n",
      s.steps, s.dt, s.strain, s.interrupted ? " (interrupted)" : "", s.pressure, s.pressure_sd, s.shear_stress,
      s.stress_ratio, s.energy, s.energy_sd, s.coordination, s.profile_shear_rate, s.profile_rms_deviation);
  for (const auto& k : s.kinetic_temperature_x) t += fmt::format("  T_kin,x {:6s}  {:.4e}\n", k.species, k.value);
  t += fmt::format("  speed           {:.0f} steps/s\n", s.steps_per_second);
  return t;
}

}  // namespace edwards
