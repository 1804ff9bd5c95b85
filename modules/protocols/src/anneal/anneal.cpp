// The Edwards-temperature experiment: trunk A -> B, paths from B, second route, quench, report.
// The run is a sequence of phases over one state (anneal_detail::anneal_run) that a checkpoint
// saves between any two steps: plan.cpp builds the routes and stages,
// checkpoint.cpp saves and restores, results.cpp makes the summary.
#include "edwards/protocols/anneal.hpp"

#include <cmath>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "detail.hpp"
#include "edwards/protocols/summary.hpp"
#include "edwards/protocols/run_output.hpp"

namespace edwards {

namespace {

using namespace anneal_detail;

void require(bool ok, const std::string& field, double value, const std::string& accepted) {
  if (!ok) throw std::invalid_argument(fmt::format("anneal: {} = {} is out of range; accepted: {}", field, value, accepted));
}
bool positive(double v) { return v > 0.0 && std::isfinite(v); }

// The summary's fixed fields; throws when there is no T_dyn for the endpoints.
anneal_summary start_summary(const anneal_parameters& p, const shear_reference& reference, std::size_t grains) {
  anneal_summary sum;
  sum.parameters = p;
  sum.reference = reference;
  sum.grains = grains;
  sum.t_dyn = endpoint_t_dyn(p.t_dyn, reference, "anneal");
  return sum;
}

std::string phase_name(const anneal_run& run) {
  switch (run.at) {
    case phase::equilibrate: return "equilibration at A";
    case phase::a_to_b: return "anneal A -> B";
    case phase::paths: return run.routes[run.position.path].name;
    case phase::done: break;
  }
  return "done";
}

// The experiment from wherever `run` stands (the start, or a restored checkpoint) to its end,
// or to a stop; then the results.
anneal_summary anneal_loop(anneal_run& run, run_output& out, const anneal_parameters& p, const shear_reference& reference,
                           const io::run_metadata& meta, anneal_summary sum) {
  const std::string ckpt_path = p.checkpoint.empty() ? default_checkpoint_path(p.output) : p.checkpoint;
  const auto stages = make_stages(p, run);
  // No kinetic bound: the thermostat sets the kinetic energy, at theta = min(T*, T_aux).
  health_monitor health(p.health, 0.0, "anneal");
  run_control::install_signal_handlers();
  run_control::options copt = p.control;
  copt.label = "anneal";
  run_control control(copt, run.done, stages.total);

  auto write_series = [&] {
    if (run.trunk_rec->s.samples() > 0) out.writer().write_series(run.trunk_rec->s);
    for (const auto& rec : run.recs)
      if (rec->s.samples() > 0) out.writer().write_series(rec->s);
  };
  // Output first, then the checkpoint: the published output then holds all the checkpoint's frames.
  auto checkpoint_now = [&] {
    const auto& d = run.active();
    health.full_check(d.state(), d.box(), d.totals(), run.done);
    write_series();
    out.publish();
    io::checkpoint c;
    c.meta = meta;
    save_run(run, c);
    archive a;
    a.put_integers("output.frames", {out.frames()});
    a.put("output.path", p.output);
    put_archive(c, a);
    store_parameters(c, "anneal", restart_key(p, run.t_dyn));
    io::write_checkpoint(ckpt_path, c);
    health.set_last_checkpoint(ckpt_path, run.done);
    control.checkpoint_written(run.done);
  };
  auto append_frame = [&](const sampler& d, const std::string& name) {
    out.append(d.state(), d.box(), d.step_count(), d.time());
    run.frame_names.push_back(name);
    return static_cast<int>(run.frame_names.size()) - 1;
  };

  // After every step: the count, health, progress, a stop (the scheduler returns) or a checkpoint
  // (at the scheduler's position: a stage's last step is a valid place to resume from).
  annealing_scheduler<sampler> scheduler;
  bool stopped = false;
  scheduler.set_stop([&](const scheduler_position& at) {
    ++run.done;
    run.position = at;
    const auto& d = run.active();
    health.after_step(d.state(), d.box(), d.totals(), run.done);
    control.report(run.done, 0.0);
    if (run_control::stop_requested() || control.stop_due(run.done)) return stopped = true;
    if (control.checkpoint_due(run.done)) checkpoint_now();
    return false;
  });

  // Runs the phase's stages from run.position; false when stopped, with the position reached.
  auto run_stages = [&](sampler& d, const std::vector<stage_t>& st) {
    if (scheduler.resume(d, st, run.position)) return true;
    run.position = scheduler.position();
    return false;
  };

  checkpoint_now();
  while (!stopped && run.at != phase::done) {
    if (run.at == phase::equilibrate) {
      if (!run_stages(*run.trunk, stages.equilibrate)) break;
      // Equilibration check: halves of the stage, and E_block against equipartition.
      const auto& s = run.trunk_rec->s;
      const auto n = s.samples(), h = n / 2;
      if (h >= 2) {
        std::vector<double> e(s.values.col(0).data(), s.values.col(0).data() + n);
        run.energy_a_first_half = mean_estimate(std::span<const double>(e.data(), static_cast<std::size_t>(h)));
        run.energy_a_second_half =
            mean_estimate(std::span<const double>(e.data() + h, static_cast<std::size_t>(n - h)));
        const double eb = s.values.col(1).tail(n - h).mean();
        run.e_block_equipartition_a = eb / (1.5 * static_cast<double>(sum.grains) * p.t_aux_a);
      }
      append_frame(*run.trunk, "A");
      run.at_a = *run.trunk;  // route 2 and the replica start here
      run.at = phase::a_to_b;
      run.position = {};
    } else if (run.at == phase::a_to_b) {
      if (!run_stages(*run.trunk, stages.a_to_b)) break;
      append_frame(*run.trunk, "B");
      run.at = phase::paths;
      run.position = {};
    } else {
      const auto k = static_cast<std::size_t>(run.position.path);
      if (!run.current) run.current.emplace(route_start(run, p, k));
      if (!run_stages(*run.current, stages.routes[k])) break;
      run.finals.push_back(std::move(*run.current));
      run.current.reset();
      run.final_frames.push_back(append_frame(run.finals.back(), run.routes[k].name));
      if (k + 1 < run.routes.size()) {
        run.position = {k + 1, 0, 0};
      } else {
        run.at = phase::done;
        run.position = {};
      }
    }
  }
  sum.interrupted = run.at != phase::done;
  checkpoint_now();
  if (sum.interrupted)
    spdlog::warn("anneal: {} at step {} of {} ({}): checkpoint {} and output {} written; continue with --restart {}",
                 run_control::stop_signal() ? fmt::format("signal {} received", run_control::stop_signal())
                                            : std::string("stop requested"),
                 run.done, stages.total, phase_name(run), ckpt_path, p.output, ckpt_path);
  summarize(run, p, reference, sum);
  sum.seconds = control.elapsed_seconds();
  write_results(out.writer(), sum, run.frame_names);
  out.finish();
  write_summary(summary_path(p.output), sum, meta);
  return sum;
}

}  // namespace

void anneal_parameters::validate() const {
  require(positive(t_star_a), "t_star_a", t_star_a, "finite, > 0");
  require(positive(t_aux_a), "t_aux_a", t_aux_a, "finite, > 0");
  require(positive(t_star_b), "t_star_b", t_star_b, "finite, > 0");
  require(positive(t_aux_b), "t_aux_b", t_aux_b, "finite, > 0");
  require(positive(t_aux_final) && t_aux_final <= t_aux_b, "t_aux_final", t_aux_final, "finite, (0, t_aux_b]");
  require(positive(quench_temperature), "quench_temperature", quench_temperature, "finite, > 0");
  require(t_dyn >= 0.0 && std::isfinite(t_dyn), "t_dyn", t_dyn, "finite, >= 0 (0: from the shear reference)");
  require(positive(path2_factor), "path2_factor", path2_factor, "finite, > 0");
  if (path_order != "together" && path_order != "t_star_first")
    throw std::invalid_argument("anneal: path_order = '" + path_order + "' is unknown; accepted: together, t_star_first");
  require(t_star_fraction > 0.0 && t_star_fraction < 1.0, "t_star_fraction", t_star_fraction, "(0, 1)");
  require(equilibrate_steps >= 1, "equilibrate_steps", static_cast<double>(equilibrate_steps), ">= 1");
  require(anneal_steps >= 1, "anneal_steps", static_cast<double>(anneal_steps), ">= 1");
  require(path_steps >= 2, "path_steps", static_cast<double>(path_steps), ">= 2");
  require(quench_steps >= 1, "quench_steps", static_cast<double>(quench_steps), ">= 1");
  require(positive(dt), "dt", dt, "finite, > 0");
  require(gamma >= 0.0 && std::isfinite(gamma), "gamma", gamma, "finite, >= 0");
  require(quench_gamma >= 0.0 && std::isfinite(quench_gamma), "quench_gamma", quench_gamma, "finite, >= 0 (0: gamma)");
  require(dt_safety >= 0.0 && std::isfinite(dt_safety), "dt_safety", dt_safety, "finite, >= 0");
  require(minimize_steps <= 1'000'000'000ULL, "minimize_steps", static_cast<double>(minimize_steps),
          "[0, 1e9] (0: no FIRE after the quench)");
  require(positive(shear_modulus), "shear_modulus", shear_modulus, "finite, > 0");
  require(poisson_ratio > -1.0 && poisson_ratio < 0.5, "poisson_ratio", poisson_ratio, "(-1, 0.5)");
  require(positive(blocked_tolerance) && blocked_tolerance < 1.0, "blocked_tolerance", blocked_tolerance, "(0, 1)");
  if (scan) {
    require(scan_points >= 2, "scan_points", static_cast<double>(scan_points), ">= 2 (with scan on)");
    require(positive(scan_factor) && scan_factor > 1.0, "scan_factor", scan_factor, "finite, > 1");
  }
  require(reference_batches >= 2, "reference_batches", static_cast<double>(reference_batches), ">= 2");
  require(reference_skip >= 0.0 && reference_skip < 1.0, "reference_skip", reference_skip, "[0, 1)");
  if (output.empty()) throw std::invalid_argument("anneal: output = '' is empty; accepted: a file path");
  control.validate();
  health.validate();
}


anneal_summary run_anneal(const io::loaded_packing& start, const shear_reference& reference,
                          const anneal_parameters& p, io::run_metadata meta) {
  p.validate();
  auto sum = start_summary(p, reference, start.state.size());
  const double t_dyn = sum.t_dyn.value;
  auto run = make_run(p, t_dyn);

  meta.subcommand = "anneal";
  meta.seed = p.seed;
  meta.set("t_star_a", p.t_star_a).set("t_aux_a", p.t_aux_a).set("t_star_b", p.t_star_b).set("t_aux_b", p.t_aux_b);
  meta.set("t_aux_final", p.t_aux_final).set("quench_temperature", p.quench_temperature);
  meta.set("t_dyn", t_dyn).set("t_dyn_error", sum.t_dyn.error).set("t_dyn_source", p.t_dyn > 0.0 ? "option" : "reference");
  meta.set("path2_factor", p.path2_factor).set("path_order", p.path_order).set("t_star_fraction", p.t_star_fraction);
  meta.set("equilibrate_steps", static_cast<std::int64_t>(p.equilibrate_steps));
  meta.set("anneal_steps", static_cast<std::int64_t>(p.anneal_steps));
  meta.set("path_steps", static_cast<std::int64_t>(p.path_steps));
  meta.set("quench_steps", static_cast<std::int64_t>(p.quench_steps));
  meta.set("minimize_steps", static_cast<std::int64_t>(p.minimize_steps));
  meta.set("record_every", static_cast<std::int64_t>(p.record_every));
  meta.set("dt", p.dt).set("gamma", p.gamma).set("quench_gamma", p.quench_gamma).set("dt_safety", p.dt_safety);
  meta.set("shear_modulus", p.shear_modulus).set("poisson_ratio", p.poisson_ratio);
  meta.set("blocked_tolerance", p.blocked_tolerance);
  meta.set("scan", static_cast<std::int64_t>(p.scan)).set("scan_points", static_cast<std::int64_t>(p.scan_points));
  meta.set("scan_factor", p.scan_factor).set("second_route", static_cast<std::int64_t>(p.second_route));
  meta.set("reference", reference.source).set("reference_batches", static_cast<std::int64_t>(p.reference_batches));
  meta.set("reference_skip", p.reference_skip);
  for (std::size_t k = 0; k < run.from_b; ++k) meta.set("endpoint_" + run.routes[k].name, run.routes[k].t_star_end);

  auxiliary_langevin_parameters lp;
  lp.t_star = p.t_star_a;
  lp.t_aux = p.t_aux_a;
  lp.dt = p.dt;
  lp.gamma = p.gamma;
  lp.dt_safety = p.dt_safety;
  lp.seed = p.seed;
  run.trunk.emplace(start.state, start.box, make_field(p), lp);
  run.trunk->set_clock(0, 0.0);
  run.trunk->draw_velocities(p.seed);  // the shear velocities are not those of the sampler

  run_output out(p.output, meta);
  out.append(run.trunk->state(), run.trunk->box(), run.trunk->step_count(), run.trunk->time());
  run.frame_names.push_back("start");
  return anneal_loop(run, out, p, reference, meta, std::move(sum));
}

anneal_summary resume_anneal(const std::string& checkpoint, const shear_reference& reference,
                             const anneal_parameters& p, io::run_metadata meta) {
  p.validate();
  const auto c = io::read_checkpoint(checkpoint);
  auto sum = start_summary(p, reference, c.state.size());
  check_parameters(c, checkpoint, "anneal", restart_key(p, sum.t_dyn.value));
  const archive a = archive_of(c);
  const auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);
  auto run = make_run(p, sum.t_dyn.value);
  restore_run(run, c, make_field(p));
  if (run.frame_names.size() != static_cast<std::size_t>(restarted.frames))
    throw std::invalid_argument(fmt::format("--restart {}: {} frame names for {} frames", checkpoint,
                                            run.frame_names.size(), restarted.frames));
  run_output out(p.output, restarted.meta, restarted.frames, restarted.source);
  spdlog::info("anneal: restarting from {} after {} steps ({})", checkpoint, run.done, phase_name(run));
  return anneal_loop(run, out, p, reference, restarted.meta, std::move(sum));
}

}  // namespace edwards
