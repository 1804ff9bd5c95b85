#include "edwards/protocols/fdt.hpp"

#include <cmath>
#include <optional>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/kinetic_temperature.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/observables/response.hpp"
#include "edwards/protocols/parameters.hpp"
#include "edwards/protocols/series_tools.hpp"
#include "edwards/protocols/run_output.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"
#include "edwards/protocols/sheared_system.hpp"

namespace edwards {

void fdt_parameters::validate() const {
  contact.validate();
  require_range("shear_rate", shear_rate, shear_rate > 0.0 && std::isfinite(shear_rate), "> 0, finite");
  require_range("dt", dt, dt >= 0.0 && std::isfinite(dt), ">= 0, finite (0: automatic)");
  require_range("transient_strain", transient_strain, transient_strain >= 0.0 && std::isfinite(transient_strain),
                ">= 0, finite");
  require_range("origins", static_cast<double>(origins), origins >= 2 && origins <= 100000,
                "[2, 100000] (the error bars are jackknifed over origins)");
  require_range("window_strain", window_strain, window_strain > 0.0 && std::isfinite(window_strain), "> 0, finite");
  require_range("lags", static_cast<double>(lags), lags >= 8 && lags <= 1000000, "[8, 1e6]");
  if (forces.empty()) throw std::invalid_argument("forces: empty; accepted: one or more amplitudes f > 0");
  for (double f : forces) require_range("forces", f, f > 0.0 && std::isfinite(f), "> 0, finite");
  fdt_analyzer{analysis};  // validates the analysis options
  if (output.empty()) throw std::invalid_argument("output: empty file name; accepted: a path");
  control.validate();
  health.validate();
}

namespace {

// Per force: the observables of its perturbed branches (and, for twins, of the unperturbed run).
struct force_channel {
  double force;
  msd displacement;
  response perturbed;
  response unperturbed;  // twin runs only: same signs, measured on the unforced trajectory
};

// The step counts of the experiment, fixed at the start and carried by the checkpoint.
struct fdt_plan {
  double dt = 0.0, energy_scale = 0.0;
  std::uint64_t interval = 1, window = 1, transient = 0, total = 0;
};

// Where the experiment stands, between two steps.
struct fdt_position {
  std::uint64_t done = 0;            // steps taken in all, branches included
  std::uint64_t transient_step = 0;  // steps of the transient taken
  std::uint64_t origin = 0;          // the current origin k
  std::uint64_t origin_taken = 0;    // 1: origin k is in the observables
  std::uint64_t phase = 0;           // < forces: branch of force `phase`; = forces: the unperturbed window
  std::uint64_t window_step = 0;     // steps of the current phase taken
  std::uint64_t completed = 0;       // origins with every window complete
};

// Everything measured, as one value that the checkpoint saves and restores.
struct fdt_observables {
  observable_set background;
  msd twin_msd;
  std::vector<force_channel> channels;

  fdt_observables(const fdt_parameters& p, const fdt_plan& plan) : twin_msd(plan.interval, p.lags) {
    background.add(energy{});
    background.add(kinetic_temperature{});
    background.add(pressure_tensor{});
    for (double f : p.forces)
      channels.push_back({f, msd(plan.interval, p.lags), response(f, p.seed, plan.interval, p.lags),
                          response(f, p.seed, plan.interval, p.lags)});
  }
  void save(archive& a) const {
    background.save(a, "bg");
    twin_msd.save(a, "twin");
    for (std::size_t j = 0; j < channels.size(); ++j) {
      const auto key = fmt::format("f{}", j);
      channels[j].displacement.save(a, key + ".msd");
      channels[j].perturbed.save(a, key + ".perturbed");
      channels[j].unperturbed.save(a, key + ".unperturbed");
    }
  }
  void restore(const archive& a) {
    background.restore(a, "bg");
    twin_msd.restore(a, "twin");
    for (std::size_t j = 0; j < channels.size(); ++j) {
      const auto key = fmt::format("f{}", j);
      channels[j].displacement.restore(a, key + ".msd");
      channels[j].perturbed.restore(a, key + ".perturbed");
      channels[j].unperturbed.restore(a, key + ".unperturbed");
    }
  }
};

restart_parameters restart_key(const fdt_parameters& p) {
  restart_parameters r;
  add_contact_parameters(r, p.contact);
  r.push_back({"shear_rate", "--rate", p.shear_rate});
  r.push_back({"dt", "--dt", p.dt});
  r.push_back({"transient_strain", "--transient-strain", p.transient_strain});
  r.push_back({"origins", "--origins", static_cast<std::int64_t>(p.origins)});
  r.push_back({"window_strain", "--window-strain", p.window_strain});
  r.push_back({"lags", "--lags", static_cast<std::int64_t>(p.lags)});
  std::string forces;
  for (double f : p.forces) forces += fmt::format("{}{}", forces.empty() ? "" : " ", f);
  r.push_back({"forces", "--force", forces});
  r.push_back({"twin", "--twin", static_cast<std::int64_t>(p.twin)});
  r.push_back({"seed", "--seed", static_cast<std::int64_t>(p.seed)});
  return r;
}

void save_state(const fdt_plan& q, const fdt_position& x, archive& a) {
  a.put_integers("fdt.plan", {static_cast<std::int64_t>(q.interval), static_cast<std::int64_t>(q.window),
                              static_cast<std::int64_t>(q.transient), static_cast<std::int64_t>(q.total)});
  Eigen::MatrixXd m(1, 2);
  m << q.dt, q.energy_scale;
  a.put("fdt.start", std::move(m));
  a.put_integers("fdt.position",
                 {static_cast<std::int64_t>(x.done), static_cast<std::int64_t>(x.transient_step),
                  static_cast<std::int64_t>(x.origin), static_cast<std::int64_t>(x.origin_taken),
                  static_cast<std::int64_t>(x.phase), static_cast<std::int64_t>(x.window_step),
                  static_cast<std::int64_t>(x.completed)});
}

std::pair<fdt_plan, fdt_position> load_state(const archive& a, const fdt_parameters& p) {
  const auto q = a.get_integers("fdt.plan");
  const auto& m = a.matrix("fdt.start", 1, 2);
  const auto x = a.get_integers("fdt.position");
  if (q.size() != 4 || x.size() != 7) throw std::invalid_argument("checkpoint: fdt.plan or fdt.position has the wrong length");
  for (const auto v : q)
    if (v < 0) throw std::invalid_argument("checkpoint: fdt.plan holds a negative count");
  for (const auto v : x)
    if (v < 0) throw std::invalid_argument("checkpoint: fdt.position holds a negative count");
  fdt_plan plan{m(0, 0), m(0, 1), static_cast<std::uint64_t>(q[0]), static_cast<std::uint64_t>(q[1]),
                static_cast<std::uint64_t>(q[2]), static_cast<std::uint64_t>(q[3])};
  fdt_position pos{static_cast<std::uint64_t>(x[0]), static_cast<std::uint64_t>(x[1]), static_cast<std::uint64_t>(x[2]),
                   static_cast<std::uint64_t>(x[3]), static_cast<std::uint64_t>(x[4]), static_cast<std::uint64_t>(x[5]),
                   static_cast<std::uint64_t>(x[6])};
  if (plan.interval == 0 || plan.window == 0 || pos.origin > p.origins || pos.phase > p.forces.size() ||
      pos.window_step > plan.window || pos.transient_step > plan.transient)
    throw std::invalid_argument("checkpoint: fdt.position is outside the experiment's plan");
  return {plan, pos};
}

// A branch exists between steps while a perturbed window is under way.
bool branch_active(const fdt_position& pos, std::size_t forces) {
  return pos.origin_taken && pos.phase < forces && pos.window_step > 0;
}

template <contact_law Law>
fdt_summary fdt_loop(sheared_dynamics<Law>& md, std::optional<sheared_dynamics<Law>>& branch, fdt_observables& ob,
                     fdt_position& pos, run_output& out, const fdt_parameters& p, const fdt_plan& plan,
                     const io::run_metadata& meta) {
  const std::string ckpt_path = p.checkpoint.empty() ? default_checkpoint_path(p.output) : p.checkpoint;
  health_monitor health(p.health, plan.energy_scale, "fdt");
  run_control::install_signal_handlers();
  run_control::options copt = p.control;
  copt.label = "fdt";
  run_control control(copt, pos.done, plan.total);
  const std::size_t nf = ob.channels.size();

  fdt_summary sum;
  sum.dt = plan.dt;
  for (const auto& s : md.state().species_table) sum.species.push_back(s.name);

  // Raw series only: the analysis runs once, at the end.
  auto write_series = [&] {
    for (const auto& s : ob.background.result()) out.writer().write_series(s);
    for (std::size_t j = 0; j < nf; ++j) {
      const auto& c = ob.channels[j];
      const std::string prefix = fmt::format("f{}_", j);
      for (auto s : c.displacement.result()) out.writer().write_series(renamed(std::move(s), prefix));
      for (auto s : c.perturbed.result()) out.writer().write_series(renamed(std::move(s), prefix));
      if (p.twin)
        for (auto s : c.unperturbed.result())
          out.writer().write_series(renamed(std::move(s), prefix + "unperturbed_"));
    }
    if (p.twin)
      for (auto s : ob.twin_msd.result()) out.writer().write_series(renamed(std::move(s), "twin_"));
  };
  auto checkpoint_now = [&] {
    const bool with_branch = branch.has_value();
    if (with_branch) health.full_check(branch->state(), branch->box(), branch->totals(), branch->step_count());
    health.full_check(md.state(), md.box(), md.totals(), md.step_count());
    write_series();
    out.publish();
    io::checkpoint c;
    c.meta = meta;
    c.seed = p.seed;
    save_dynamics(md, c);
    archive a;
    if (with_branch) save_dynamics(*branch, a, "branch");
    ob.save(a);
    save_state(plan, pos, a);
    a.put_integers("output.frames", {out.frames()});
    a.put("output.path", p.output);
    put_archive(c, a);
    store_parameters(c, "fdt", restart_key(p));
    io::write_checkpoint(ckpt_path, c);
    health.set_last_checkpoint(ckpt_path, md.step_count());
    control.checkpoint_written(pos.done);
  };
  auto advance = [&](auto& dyn) {
    dyn.step();
    ++pos.done;
    health.after_step(dyn.state(), dyn.box(), dyn.totals(), dyn.step_count());
    control.report(pos.done, dyn.box().strain());
  };

  checkpoint_now();
  for (;;) {
    if (pos.transient_step < plan.transient) {
      advance(md);
      ++pos.transient_step;
    } else if (pos.origin >= p.origins) {
      break;
    } else {
      if (!pos.origin_taken) {
        const auto o = observe(md);
        if (p.twin) ob.twin_msd.add_origin(o);
        for (auto& c : ob.channels) {
          c.displacement.add_origin(o);
          c.perturbed.add_origin(o);
          if (p.twin) c.unperturbed.add_origin(o);
        }
        pos.origin_taken = 1;
        pos.phase = 0;
        pos.window_step = 0;
      }
      if (pos.phase < nf) {
        auto& c = ob.channels[pos.phase];
        if (!branch) {
          // The force acts from t_w: it is added to the forces of step t_w, which the first half
          // kick uses, and is in every later evaluation. No re-evaluation of step t_w: the branch
          // shares the unperturbed run's forces there, springs and damping included.
          branch.emplace(md);
          auto& f = perturbation_of(*branch);
          f.set(c.force, 0, c.perturbed.signs(pos.origin), branch->step_count());
          f.accumulate(branch->state(), branch->box(), branch->dt(), branch->step_count());
        }
        advance(*branch);
        if (++pos.window_step % plan.interval == 0) {
          const auto o = observe(*branch);
          c.displacement.sample(o);
          c.perturbed.sample(o);
        }
        if (pos.window_step == plan.window) {
          branch.reset();
          ++pos.phase;
          pos.window_step = 0;
        }
      } else {
        advance(md);
        if (++pos.window_step % plan.interval == 0) {
          const auto o = observe(md);
          ob.background.sample(o);
          if (p.twin) {
            ob.twin_msd.sample(o);
            for (auto& c : ob.channels) c.unperturbed.sample(o);
          }
        }
        if (pos.window_step == plan.window) {
          ++pos.completed;
          out.append(md.state(), md.box(), md.step_count(), md.time());
          ++pos.origin;
          pos.origin_taken = 0;
          pos.phase = 0;
          pos.window_step = 0;
        }
      }
    }
    if (run_control::stop_requested() || control.stop_due(pos.done)) {
      sum.interrupted = true;
      break;
    }
    if (control.checkpoint_due(pos.done)) checkpoint_now();
  }
  checkpoint_now();
  if (sum.interrupted)
    spdlog::warn("fdt: {} after {} steps: checkpoint {} and output {} written; continue with --restart {}",
                 run_control::stop_signal() ? fmt::format("signal {} received", run_control::stop_signal())
                                            : std::string("stop requested"),
                 pos.done, ckpt_path, p.output, ckpt_path);
  sum.steps_total = pos.done;
  const std::size_t completed = pos.completed;
  auto& w = out.writer();

  // The analysis takes complete origins only: an interrupted window has fewer lags than the others.
  if (completed >= 2) {
    const fdt_analyzer analyzer(p.analysis);
    for (std::size_t j = 0; j < nf; ++j) {
      const auto& c = ob.channels[j];
      const auto& twin_b = ob.twin_msd.per_origin();
      const auto& b = p.twin ? twin_b : c.displacement.per_origin();
      const auto& chi = c.perturbed.per_origin();
      const auto& chi0 = c.unperturbed.per_origin();
      Eigen::Index cols = chi.front().samples();
      for (std::size_t k = 0; k < completed; ++k) cols = std::min({cols, chi[k].samples(), b[k].samples()});
      fdt_data data;
      data.lag.assign(chi.front().time.begin(), chi.front().time.begin() + cols);
      const auto rows = static_cast<Eigen::Index>(completed);
      for (std::size_t s = 0; s < sum.species.size(); ++s) {
        const auto col = static_cast<Eigen::Index>(s);
        Eigen::MatrixXd bm(rows, cols), chim(rows, cols);
        for (Eigen::Index k = 0; k < rows; ++k) {
          const auto ku = static_cast<std::size_t>(k);
          bm.row(k) = b[ku].values.col(col).head(cols).transpose();
          chim.row(k) = chi[ku].values.col(col).head(cols).transpose();
          if (p.twin) chim.row(k) -= chi0[ku].values.col(col).head(cols).transpose();
        }
        data.components.push_back({sum.species[s], bm, chim});
      }
      auto result = analyzer.analyze(data);
      for (auto s : result.to_series()) w.write_series(renamed(std::move(s), fmt::format("f{}_", j)));
      for (const auto& comp : result.components) {
        const auto group = fmt::format("/results/f{}/{}", j, comp.name);
        w.set_attribute(group, "force", c.force);
        w.set_attribute(group, "T_dyn", comp.temperature.value);
        w.set_attribute(group, "T_dyn_error", comp.temperature.error);
      }
      w.set_attribute(fmt::format("/results/f{}", j), "force", c.force);
      if (result.components.size() >= 2) {
        const auto r = result.temperature_ratio(result.components[0].name, result.components[1].name);
        w.set_attribute(fmt::format("/results/f{}", j), "species_ratio", r.value);
        w.set_attribute(fmt::format("/results/f{}", j), "species_ratio_error", r.error);
      }
      sum.per_force.push_back({c.force, std::move(result)});
    }
  }
  const auto bg = ob.background.result();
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
      w.set_attribute(group, "ratio", cmp.ratio.value);
      w.set_attribute(group, "ratio_error", cmp.ratio.error);
      w.set_attribute(group, "z", cmp.difference.z);
    }
  for (std::size_t sp = 0; sp < sum.species.size() && sp < sum.kinetic_temperature_x.size(); ++sp) {
    w.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_x", sum.kinetic_temperature_x[sp]);
    w.set_attribute("/results/kinetic/" + sum.species[sp], "T_kin_3d", sum.kinetic_temperature_3d[sp]);
  }
  w.set_attribute("/results", "energy_mean", sum.energy_mean);
  w.set_attribute("/results", "energy_sd", sum.energy_sd);
  w.set_attribute("/results", "pressure", sum.pressure);
  w.set_attribute("/results", "interrupted", static_cast<std::int64_t>(sum.interrupted));
  w.set_attribute("/results", "completed_origins", static_cast<std::int64_t>(completed));
  sum.seconds = control.elapsed_seconds();
  out.finish();
  return sum;
}

}  // namespace

fdt_summary run_fdt(const io::loaded_packing& start, const fdt_parameters& p, io::run_metadata meta) {
  p.validate();
  io::validate_packing(start.state, start.box, "the starting packing");
  fdt_plan plan;
  plan.dt = choose_time_step(p.dt, start.state, start.box, p.contact);
  const auto steps_for = [&](const char* field, double strain) {
    const double n = std::ceil(strain / (p.shear_rate * plan.dt));
    require_range(field, strain, n <= max_run_steps,
                  fmt::format("at most {:g} steps: strain / (shear_rate dt) = {:g} at dt = {:g}", max_run_steps, n, plan.dt));
    return static_cast<std::uint64_t>(n);
  };
  plan.interval = std::max<std::uint64_t>(1, steps_for("window_strain", p.window_strain) / p.lags);
  plan.window = plan.interval * p.lags;
  plan.transient = steps_for("transient_strain", p.transient_strain);
  const double total = static_cast<double>(plan.transient) +
                       static_cast<double>(p.origins) * static_cast<double>(plan.window) * static_cast<double>(p.forces.size() + 1);
  require_range("origins", static_cast<double>(p.origins), total <= max_run_steps,
                fmt::format("a run of at most {:g} steps in all (this one: {:g})", max_run_steps, total));
  plan.total = plan.transient + p.origins * plan.window * (p.forces.size() + 1);

  meta.subcommand = "fdt";
  meta.seed = p.seed;
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", plan.dt).set("transient_steps", static_cast<std::int64_t>(plan.transient));
  meta.set("origins", static_cast<std::int64_t>(p.origins)).set("window_steps", static_cast<std::int64_t>(plan.window));
  meta.set("sample_interval", static_cast<std::int64_t>(plan.interval)).set("lags", static_cast<std::int64_t>(p.lags));
  meta.set("twin", static_cast<std::int64_t>(p.twin)).set("einstein_factor", p.analysis.einstein_factor);
  for (std::size_t j = 0; j < p.forces.size(); ++j) meta.set(fmt::format("force_{}", j), p.forces[j]);

  return with_contact_law(p.contact, [&](auto law) {
    lees_edwards_box box = start.box;
    box.set_shear_rate(p.shear_rate);
    auto md = make_sheared_dynamics(start.state, box, law, plan.dt);
    md.set_clock(start.step, start.time);
    md.state().v.setZero();
    md.state().w.setZero();
    md.impose_streaming_profile();
    md.compute_forces();
    plan.energy_scale = md.totals().energy;
    run_output out(p.output, meta);
    out.append(md.state(), md.box(), md.step_count(), md.time());
    std::optional<decltype(md)> branch;
    fdt_observables ob(p, plan);
    fdt_position pos;
    return fdt_loop(md, branch, ob, pos, out, p, plan, meta);
  });
}

fdt_summary resume_fdt(const std::string& checkpoint, const fdt_parameters& p, io::run_metadata meta) {
  p.validate();
  const auto c = io::read_checkpoint(checkpoint);
  check_parameters(c, checkpoint, "fdt", restart_key(p));
  const archive a = archive_of(c);
  auto [plan, pos] = load_state(a, p);
  const auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);
  return with_contact_law(p.contact, [&](auto law) {
    auto md = restore_dynamics(c, law);
    std::optional<decltype(md)> branch;
    if (branch_active(pos, p.forces.size())) {
      branch.emplace(md);
      restore_dynamics(*branch, a, "branch");
    }
    fdt_observables ob(p, plan);
    ob.restore(a);
    run_output out(p.output, restarted.meta, restarted.frames, restarted.source);
    spdlog::info("fdt: restarting from {} after {} of {} steps", checkpoint, pos.done, plan.total);
    return fdt_loop(md, branch, ob, pos, out, p, plan, restarted.meta);
  });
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
