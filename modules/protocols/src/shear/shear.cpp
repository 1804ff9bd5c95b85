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
#include "edwards/protocols/run_output.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "edwards/protocols/summary.hpp"

namespace edwards {

void shear_parameters::validate() const {
  contact.validate();
  require_range("shear_rate", shear_rate, shear_rate >= 0.0 && std::isfinite(shear_rate), ">= 0, finite");
  if (steps == 0)
    require_range("strain", strain, strain > 0.0 && std::isfinite(strain), "> 0, finite (or give steps)");
  require_range("steps", static_cast<double>(steps), static_cast<double>(steps) <= max_run_steps,
                fmt::format("[0, {:g}] (0: from strain)", max_run_steps));
  require_range("dt", dt, dt >= 0.0 && std::isfinite(dt), ">= 0, finite (0: automatic)");
  require_range("profile_bins", static_cast<double>(profile_bins), profile_bins >= 2 && profile_bins <= 1000,
                "[2, 1000]");
  require_range("transient_fraction", transient_fraction, transient_fraction >= 0.0 && transient_fraction < 1.0,
                "[0, 1)");
  if (steps == 0 && shear_rate == 0.0)
    throw std::invalid_argument("shear: with shear_rate = 0 the run length must be given as steps (accepted: steps > 0)");
  require_range("frame_strain", frame_strain, frame_strain >= 0.0 && std::isfinite(frame_strain),
                ">= 0, finite (0: frames by frame_every)");
  if (frame_strain > 0.0 && frame_every > 0)
    throw std::invalid_argument(fmt::format("shear: frame_every = {} and frame_strain = {} both given; accepted: one of "
                                            "them", frame_every, frame_strain));
  if (frame_strain > 0.0 && shear_rate == 0.0)
    throw std::invalid_argument("shear: frame_strain > 0 with shear_rate = 0 never reaches a frame; accepted: "
                                "frame_every in steps");
  if (output.empty()) throw std::invalid_argument("output: empty file name; accepted: a path");
  control.validate();
  health.validate();
}

std::uint64_t frame_interval(const shear_parameters& p, double dt) {
  if (p.frame_strain <= 0.0) return p.frame_every;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(p.frame_strain / (p.shear_rate * dt))));
}

std::uint64_t shear_steps(const shear_parameters& p, double dt) {
  if (p.steps > 0) return p.steps;
  const double n = std::ceil(p.strain / (p.shear_rate * dt));
  require_range("strain", p.strain, n <= max_run_steps,
                fmt::format("at most {:g} steps: strain / (shear_rate dt) = {:g} steps at dt = {:g}", max_run_steps, n, dt));
  return static_cast<std::uint64_t>(n);
}

// summary.json: the averages after the transient, as in /results (docs/reference/summary.md).
void write_shear_summary(const std::string& path, const shear_summary& s, const shear_parameters& p,
                         const io::run_metadata& meta) {
  summary_writer w(meta);
  w.text("/output", p.output).flag("/interrupted", s.interrupted);
  w.integer("/steps", static_cast<std::int64_t>(s.steps)).number("/dt", s.dt).number("/strain", s.strain);
  w.number("/transient_fraction", p.transient_fraction);
  w.value_error("/pressure_during_shear", s.pressure, s.pressure_error).number("/pressure_sd", s.pressure_sd);
  const double mpa = meta.units.pressure_pa() / 1e6;
  w.value_error("/pressure_during_shear_mpa", s.pressure * mpa, s.pressure_error * mpa);
  w.value_error("/shear_stress", s.shear_stress, s.shear_stress_error).number("/stress_ratio", s.stress_ratio);
  w.quantity("/energy_shear", s.energy, s.energy_error, "energy").number("/energy_shear_sd", s.energy_sd);
  w.value_error("/coordination", s.coordination, s.coordination_error);
  for (const auto& k : s.kinetic_temperature_x) w.quantity_in("/t_kin_x", k.species, k.value, k.error, "temperature");
  w.quantity("/profile_shear_rate", s.profile_shear_rate, std::nan(""), "rate");
  w.number("/profile_rms_deviation", s.profile_rms_deviation);
  w.write(path);
}

// The parameters that shape the run (a restart must repeat them).
restart_parameters shear_restart_key(const shear_parameters& p) {
  restart_parameters r;
  add_contact_parameters(r, p.contact);
  r.push_back({"shear_rate", "--rate", p.shear_rate});
  r.push_back({"strain", "--strain", p.strain});
  r.push_back({"steps", "--steps", static_cast<std::int64_t>(p.steps)});
  r.push_back({"dt", "--dt", p.dt});
  r.push_back({"sample_every", "--sample-every", static_cast<std::int64_t>(p.sample_every)});
  r.push_back({"frame_every", "--frame-every", static_cast<std::int64_t>(p.frame_every)});
  r.push_back({"frame_strain", "--frame-strain", p.frame_strain});
  r.push_back({"profile_bins", "--profile-bins", static_cast<std::int64_t>(p.profile_bins)});
  r.push_back({"transient_fraction", "transient_fraction", p.transient_fraction});
  r.push_back({"keep_velocities", "--keep-velocities", static_cast<std::int64_t>(p.keep_velocities)});
  return r;
}

observable_set make_shear_observables(const shear_parameters& p) {
  observable_set obs;
  obs.add(energy{});
  obs.add(pressure_tensor{});
  obs.add(kinetic_temperature{});
  obs.add(coordination{});
  obs.add(velocity_profile{p.profile_bins});
  return obs;
}

void summarise_shear(shear_summary& sum, const std::vector<series>& results, const observable_set& obs,
                     const shear_parameters& p, double box_length) {
  const double skip = p.transient_fraction;
  const auto& pt = find_series(results, "pressure_tensor");
  std::tie(sum.pressure, sum.pressure_sd) = column_mean(pt, column_index(pt, "pressure"), skip);
  sum.pressure_error = batch_mean_error(pt, column_index(pt, "pressure"), skip);
  sum.shear_stress = -column_mean(pt, column_index(pt, "yz"), skip).first;
  sum.shear_stress_error = batch_mean_error(pt, column_index(pt, "yz"), skip);
  sum.stress_ratio = sum.pressure > 0.0 ? sum.shear_stress / sum.pressure : 0.0;
  const auto& en = find_series(results, "energy");
  std::tie(sum.energy, sum.energy_sd) = column_mean(en, column_index(en, "E"), skip);
  sum.energy_error = batch_mean_error(en, column_index(en, "E"), skip);
  const auto& co = find_series(results, "coordination");
  sum.coordination = column_mean(co, 0, skip).first;
  sum.coordination_error = batch_mean_error(co, 0, skip);
  const auto& tk = find_series(results, "kinetic_temperature_x");
  sum.kinetic_temperature_x.clear();
  for (std::size_t k = 0; k < tk.columns.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    sum.kinetic_temperature_x.push_back({tk.columns[k], column_mean(tk, c, skip).first, batch_mean_error(tk, c, skip)});
  }
  if (const auto* vp = obs.find<velocity_profile>()) {
    const auto fit = vp->fit();
    sum.profile_shear_rate = fit.slope;
    sum.profile_rms_deviation = p.shear_rate > 0.0 ? fit.rms_deviation / (p.shear_rate * box_length) : 0.0;
  }
}

void write_shear_series(io::trajectory_writer& w, const observable_set& obs) {
  // The velocity profile is a function of z over the whole run, not a time series: a result.
  for (std::size_t k = 0; k < obs.size(); ++k)
    for (const auto& s : obs[k].result()) {
      if (obs[k].get_if<velocity_profile>()) w.write_result_series(s);
      else w.write_series(s);
    }
}

void write_shear_results(io::trajectory_writer& w, const shear_summary& sum) {
  w.set_attribute("/results", "pressure", sum.pressure);
  w.set_attribute("/results", "shear_stress", sum.shear_stress);
  w.set_attribute("/results", "energy_mean", sum.energy);
  w.set_attribute("/results", "energy_sd", sum.energy_sd);
  w.set_attribute("/results", "coordination", sum.coordination);
  w.set_attribute("/results", "pressure_error", sum.pressure_error);
  w.set_attribute("/results", "energy_mean_error", sum.energy_error);
  w.set_attribute("/results", "coordination_error", sum.coordination_error);
  w.set_attribute("/results", "interrupted", static_cast<std::int64_t>(sum.interrupted));
  for (const auto& k : sum.kinetic_temperature_x) {
    w.set_attribute("/results/kinetic/" + k.species, "T_kin_x", k.value);
    w.set_attribute("/results/kinetic/" + k.species, "T_kin_x_error", k.error);
  }
}

shear_plan make_shear_plan(const shear_parameters& p, const io::loaded_packing& start) {
  shear_plan plan;
  plan.dt = choose_time_step(p.dt, start.state, start.box, p.contact);
  plan.steps = shear_steps(p, plan.dt);
  plan.every = p.sample_every > 0 ? p.sample_every : std::max<std::uint64_t>(1, plan.steps / 2000);
  plan.first = start.step;
  plan.last = start.step + plan.steps;
  plan.start_time = start.time;
  plan.start_strain = start.box.strain();
  return plan;
}

void save_shear_plan(const shear_plan& q, archive& a) {
  a.put_integers("shear.plan", {static_cast<std::int64_t>(q.steps), static_cast<std::int64_t>(q.every),
                                static_cast<std::int64_t>(q.first), static_cast<std::int64_t>(q.last)});
  Eigen::MatrixXd m(1, 4);
  m << q.dt, q.start_time, q.start_strain, q.energy_scale;
  a.put("shear.start", std::move(m));
}

shear_plan load_shear_plan(const archive& a) {
  const auto n = a.get_integers("shear.plan");
  const auto& m = a.matrix("shear.start", 1, 4);
  if (n.size() != 4 || n[0] <= 0 || n[1] <= 0 || n[2] < 0 || n[3] != n[2] + n[0])
    throw std::invalid_argument("checkpoint: shear.plan is not [steps > 0, every > 0, first, first + steps]");
  return {m(0, 0), static_cast<std::uint64_t>(n[0]), static_cast<std::uint64_t>(n[1]), static_cast<std::uint64_t>(n[2]),
          static_cast<std::uint64_t>(n[3]), m(0, 1), m(0, 2), m(0, 3)};
}

namespace {

// The run from wherever md stands (the start, or a restored checkpoint) to the plan's last step.
template <contact_law Law>
shear_summary shear_loop(sheared_dynamics<Law>& md, observable_set& obs, run_output& out, const shear_parameters& p,
                         const shear_plan& plan, const io::run_metadata& meta) {
  const std::string ckpt_path = p.checkpoint.empty() ? default_checkpoint_path(p.output) : p.checkpoint;
  health_monitor health(p.health, plan.energy_scale, "shear");
  run_control::install_signal_handlers();
  run_control::options copt = p.control;
  copt.label = "shear";
  run_control control(copt, md.step_count(), plan.last);

  auto write_series = [&] { write_shear_series(out.writer(), obs); };
  // Output first, then the checkpoint: the published output then holds all the checkpoint's frames.
  auto checkpoint_now = [&] {
    health.full_check(md.state(), md.box(), md.totals(), md.step_count());
    write_series();
    out.publish();
    io::checkpoint c;
    c.meta = meta;
    save_dynamics(md, c);
    archive a;
    obs.save(a, "obs");
    save_shear_plan(plan, a);
    a.put_integers("output.frames", {out.frames()});
    a.put("output.path", p.output);
    put_archive(c, a);
    store_parameters(c, "shear", shear_restart_key(p));
    io::write_checkpoint(ckpt_path, c);
    health.set_last_checkpoint(ckpt_path, md.step_count());
    control.checkpoint_written(md.step_count());
  };

  shear_summary sum;
  const std::uint64_t frame_every = frame_interval(p, plan.dt);
  const std::uint64_t first_step = md.step_count();
  checkpoint_now();
  while (md.step_count() < plan.last) {
    md.step();
    health.after_step(md.state(), md.box(), md.totals(), md.step_count());
    if (md.step_count() % plan.every == 0) obs.sample(observe(md));
    if (frame_every > 0 && md.step_count() % frame_every == 0)
      out.append(md.state(), md.box(), md.step_count(), md.time());
    control.report(md.step_count(), md.box().strain());
    if (run_control::stop_requested() || control.stop_due(md.step_count())) {
      sum.interrupted = true;
      break;
    }
    if (control.checkpoint_due(md.step_count())) checkpoint_now();
  }
  if (!sum.interrupted && !out.has_frame_at(md.step_count()))
    out.append(md.state(), md.box(), md.step_count(), md.time());
  checkpoint_now();
  if (sum.interrupted)
    spdlog::warn("shear: {} at step {}: checkpoint {} and output {} written; continue with --restart {}",
                 run_control::stop_signal() ? fmt::format("signal {} received", run_control::stop_signal())
                                            : std::string("stop requested"),
                 md.step_count(), ckpt_path, p.output, ckpt_path);

  const auto results = obs.result();
  sum.steps = md.step_count() - plan.first;
  sum.dt = plan.dt;
  sum.strain = md.box().strain() - plan.start_strain;
  summarise_shear(sum, results, obs, p, md.box().length());
  sum.steps_per_second = static_cast<double>(md.step_count() - first_step) / std::max(1e-9, control.elapsed_seconds());
  write_shear_results(out.writer(), sum);
  out.finish();
  write_shear_summary(summary_path(p.output), sum, p, meta);
  return sum;
}

}  // namespace

shear_summary run_shear(const io::loaded_packing& start, const shear_parameters& p, io::run_metadata meta) {
  p.validate();
  io::validate_packing(start.state, start.box, "the starting packing");
  shear_plan plan = make_shear_plan(p, start);
  meta.subcommand = "shear";
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", plan.dt).set("steps", static_cast<std::int64_t>(plan.steps));
  meta.set("sample_every", static_cast<std::int64_t>(plan.every)).set("strain_start", start.box.strain());
  meta.set("frame_interval", static_cast<std::int64_t>(frame_interval(p, plan.dt)));

  return with_contact_law(p.contact, [&](auto law) {
    lees_edwards_box box = start.box;
    box.set_shear_rate(p.shear_rate);
    auto md = make_sheared_dynamics(start.state, box, law, plan.dt);
    md.set_clock(start.step, start.time);
    if (!p.keep_velocities) {
      md.state().v.setZero();
      md.state().w.setZero();
      md.impose_streaming_profile();
      md.compute_forces();
    }
    plan.energy_scale = md.totals().energy;
    auto obs = make_shear_observables(p);
    run_output out(p.output, meta);
    out.append(md.state(), md.box(), md.step_count(), md.time());
    obs.sample(observe(md));
    return shear_loop(md, obs, out, p, plan, meta);
  });
}

shear_summary resume_shear(const std::string& checkpoint, const shear_parameters& p, io::run_metadata meta) {
  p.validate();
  const auto c = io::read_checkpoint(checkpoint);
  check_parameters(c, checkpoint, "shear", shear_restart_key(p));
  const archive a = archive_of(c);
  if (a.contains("shear.backend"))
    throw std::invalid_argument("--restart " + checkpoint +
                                ": written by shear --backend lammps (accepted: a native shear checkpoint; continue it "
                                "with --backend lammps)");
  const auto plan = load_shear_plan(a);
  const auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);
  return with_contact_law(p.contact, [&](auto law) {
    auto md = restore_dynamics(c, law);
    auto obs = make_shear_observables(p);
    obs.restore(a, "obs");
    run_output out(p.output, restarted.meta, restarted.frames, restarted.source);
    spdlog::info("shear: restarting from {} at step {} of {}", checkpoint, md.step_count(), plan.last);
    return shear_loop(md, obs, out, p, plan, restarted.meta);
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
