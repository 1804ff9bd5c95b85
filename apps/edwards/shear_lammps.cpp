#include "shear_lammps.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "edwards/io/snapshot.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/parameters.hpp"
#include "edwards/protocols/run_control.hpp"
#include "edwards/protocols/run_output.hpp"
#include "edwards/protocols/shear.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"
#include "edwards/io/checkpoint.hpp"
#include "edwards/observables/archive.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "edwards/protocols/summary.hpp"
#ifdef EDWARDS_HAVE_LAMMPS
#include "edwards/lammps/lammps_dynamics.hpp"
#include "fdt_lammps_engine.hpp"
#endif

namespace edwards::cli {

#ifndef EDWARDS_HAVE_LAMMPS

bool lammps_backend_built() { return false; }

int shear_with_lammps(const std::string&, const shear_parameters&, const std::string&, io::run_metadata) {
  throw std::invalid_argument(
      "--backend = lammps, but this edwards was built without the LAMMPS backend (accepted: native; install "
      "liblammps-dev and libopenmpi-dev, scripts/setup.sh, and rebuild)");
}

#else

bool lammps_backend_built() { return true; }

namespace {

observation observe(const lammps_dynamics& d) {
  observation o{d.state(), d.box(), &d.totals(), d.step_count(), d.time()};
  o.contact_numbers = &d.contact_numbers();
  return o;
}

// The run from wherever d stands (the start, or a restart's fork) to the plan's last step.
int shear_loop(lammps_dynamics& d, observable_set& obs, std::optional<run_output>& out, const shear_parameters& p,
               const shear_plan& q, const io::run_metadata& meta) {
  const std::string ckpt_path = p.checkpoint.empty() ? default_checkpoint_path(p.output) : p.checkpoint;
  const bool root = d.rank() == 0;
  health_monitor health(p.health, q.energy_scale, "shear");
  run_control::options copt = p.control;
  copt.label = "shear";
  // The ranks would each read their own clock: with more than one, checkpoints by steps only.
  if (d.ranks() > 1 && copt.checkpoint_seconds > 0.0) {
    if (root)
      spdlog::info("shear: --checkpoint-seconds {} not used on {} MPI ranks (the ranks cannot agree on a wall time; "
                   "use --checkpoint-every)", copt.checkpoint_seconds, d.ranks());
    copt.checkpoint_seconds = 0.0;
  }
  if (!root) copt.progress_seconds = 0.0;
  run_control control(copt, d.step_count(), q.last);
  const std::uint64_t first_step = d.step_count();

  // The checkpoint holds the fork data (collective: every rank builds it, rank 0 writes), and the
  // run continues in a fork made from that same data, as a restart does: from here on the two
  // are the same LAMMPS run, bit for bit. Output first, then the checkpoint (as natively).
  auto checkpoint_now = [&] {
    health.full_check(d.state(), d.box(), d.totals(), d.step_count());
    const lammps_fork_data data = d.fork_data();
    if (out) {
      write_shear_series(out->writer(), obs);
      out->publish();
      io::checkpoint c;
      c.meta = meta;
      c.state = data.state;
      c.box = data.box;
      c.step = data.step;
      c.time = data.time;
      c.dt = q.dt;
      archive a;
      save_fork_data(data, a, "engine");
      obs.save(a, "obs");
      save_shear_plan(q, a);
      a.put("shear.backend", std::string("lammps"));
      a.put_integers("shear.engine_ranks", {static_cast<std::int64_t>(d.ranks())});
      a.put_integers("output.frames", {out->frames()});
      a.put("output.path", p.output);
      put_archive(c, a);
      store_parameters(c, "shear", shear_restart_key(p));
      io::write_checkpoint(ckpt_path, c);
      health.set_last_checkpoint(ckpt_path, data.step);
    }
    control.checkpoint_written(data.step);
    if (data.step < q.last) {
      const lammps_options o = d.options();
      d = lammps_dynamics::from_fork_data(data, o);
    }
  };

  shear_summary sum;
  const std::uint64_t frame_every = frame_interval(p, q.dt);
  checkpoint_now();
  // Steps are run in batches up to the next sample, frame, checkpoint by steps or stop: the state
  // is gathered only there.
  while (d.step_count() < q.last) {
    const auto now = d.step_count();
    std::uint64_t next = std::min(q.last, (now / q.every + 1) * q.every);
    if (frame_every > 0) next = std::min(next, (now / frame_every + 1) * frame_every);
    next = now + control.steps_to_next_event(now, next - now);
    d.advance(next - now);
    if (d.step_count() % q.every == 0) {
      health.full_check(d.state(), d.box(), d.totals(), d.step_count());
      obs.sample(observe(d));
    }
    if (out && frame_every > 0 && d.step_count() % frame_every == 0)
      out->append(d.state(), d.box(), d.step_count(), d.time());
    if (root) control.report_now(d.step_count(), d.box().strain());
    if (control.stop_due(d.step_count())) {
      sum.interrupted = true;
      break;
    }
    if (d.step_count() < q.last && control.checkpoint_due_now(d.step_count())) checkpoint_now();
  }
  if (!sum.interrupted && out && !out->has_frame_at(d.step_count()))
    out->append(d.state(), d.box(), d.step_count(), d.time());
  checkpoint_now();
  if (sum.interrupted && root)
    spdlog::warn("shear: stop requested at step {}: checkpoint {} and output {} written; continue with --restart {}",
                 d.step_count(), ckpt_path, p.output, ckpt_path);

  // The summary as run_shear computes it (shear.hpp).
  const auto results = obs.result();
  sum.steps = d.step_count() - q.first;
  sum.dt = q.dt;
  sum.strain = d.box().strain() - q.start_strain;
  summarise_shear(sum, results, obs, p, d.box().length());
  sum.steps_per_second = static_cast<double>(d.step_count() - first_step) / std::max(1e-9, control.elapsed_seconds());
  if (out) {
    write_shear_results(out->writer(), sum);
    out->finish();
    write_shear_summary(summary_path(p.output), sum, p, meta);
    fmt::print("{}", format_summary(sum));
    fmt::print("  backend         LAMMPS on {} MPI rank{}\n", d.ranks(), d.ranks() == 1 ? "" : "s");
    fmt::print("  output          {}\n", p.output);
  }
  return sum.interrupted ? run_control::interrupted_exit_code() : 0;
}

int resume_with_lammps(const std::string& checkpoint, const shear_parameters& p, io::run_metadata meta) {
  // Every rank reads the checkpoint (each builds its part of the restored LAMMPS instance).
  const auto c = io::read_checkpoint(checkpoint);
  check_parameters(c, checkpoint, "shear", shear_restart_key(p));
  const archive a = archive_of(c);
  if (!a.contains("shear.backend"))
    throw std::invalid_argument("--restart " + checkpoint +
                                ": a native shear checkpoint (accepted: one written by shear --backend lammps; continue "
                                "it without --backend)");
  const shear_plan q = load_shear_plan(a);
  auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);
  lammps_options lo;
  lo.contact = p.contact;
  lo.dt = q.dt;
  lammps_dynamics d = lammps_dynamics::from_fork_data(load_fork_data(c.state, a, "engine"), lo);
  const bool root = d.rank() == 0;
  if (!root) spdlog::set_level(spdlog::level::off);
  restarted.meta.set("restart_mpi_ranks", static_cast<std::int64_t>(d.ranks()));
  auto obs = make_shear_observables(p);
  obs.restore(a, "obs");
  std::optional<run_output> out;  // rank 0 only
  if (root) {
    const auto saved = a.get_integers("shear.engine_ranks");
    if (saved.size() == 1 && saved[0] != d.ranks())
      spdlog::warn("shear: {} was written on {} MPI ranks, this restart runs on {}: it continues the run, but not bit "
                   "for bit (the domain decomposition orders LAMMPS' sums)", checkpoint, saved[0], d.ranks());
    out.emplace(p.output, restarted.meta, restarted.frames, restarted.source);
    spdlog::info("shear: restarting from {} at step {} of {} (lammps backend)", checkpoint, d.step_count(), q.last);
  }
  return shear_loop(d, obs, out, p, q, restarted.meta);
}

}  // namespace

int shear_with_lammps(const std::string& input, const shear_parameters& p, const std::string& restart,
                      io::run_metadata meta) {
  p.validate();
  if (!restart.empty()) return resume_with_lammps(restart, p, meta);
  const auto start = io::read_packing(input);
  io::validate_packing(start.state, start.box, "the starting packing");
  shear_plan q = make_shear_plan(p, start);

  particle_state s = start.state;
  lees_edwards_box box = start.box;
  box.set_shear_rate(p.shear_rate);
  if (!p.keep_velocities) {
    s.v.setZero();
    s.w.setZero();
    for (Eigen::Index i = 0; i < s.n(); ++i) s.v(1, i) = box.streaming_velocity(s.x(2, i));
  }
  lammps_options lo;
  lo.contact = p.contact;
  lo.dt = q.dt;
  lammps_dynamics d(s, box, lo);
  d.set_clock(start.step, start.time);
  q.energy_scale = d.totals().energy;
  const bool root = d.rank() == 0;
  if (!root) spdlog::set_level(spdlog::level::off);

  meta.subcommand = "shear";
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", q.dt).set("steps", static_cast<std::int64_t>(q.steps));
  meta.set("sample_every", static_cast<std::int64_t>(q.every)).set("strain_start", start.box.strain());
  meta.set("backend", std::string("lammps")).set("mpi_ranks", static_cast<std::int64_t>(d.ranks()));

  observable_set obs = make_shear_observables(p);
  std::optional<run_output> out;  // rank 0 only
  if (root) out.emplace(p.output, meta);
  if (out) out->append(d.state(), d.box(), d.step_count(), d.time());
  obs.sample(observe(d));
  return shear_loop(d, obs, out, p, q, meta);
}

#endif

}  // namespace edwards::cli
