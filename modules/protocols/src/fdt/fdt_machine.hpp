#pragma once
// Internal to fdt (fdt.cpp): the main loop of a run, for the native dynamics and for an engine.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "edwards/core/parallel.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/run_control.hpp"
#include "edwards/protocols/run_output.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"
#include "edwards/protocols/summary.hpp"
#include "fdt_dynamics.hpp"
#include "fdt_ranks.hpp"
#include "fdt_trajectory.hpp"

namespace edwards::fdt_detail {

// fdt.cpp: the parameters a restart must match, and the plan in a checkpoint.
restart_parameters restart_key(const fdt_parameters& p);
void save_plan(const fdt_plan& q, archive& a);

// Steps one trajectory takes per round before the main thread looks again (signals, progress,
// wall-clock checkpoints): ~0.1 s of a 200-grain packing.
constexpr std::uint64_t round_steps = 2048;

// The main loop, as a machine with named steps:
//
//   checkpoint, then rounds until every trajectory is done or a stop is due:
//     advance   every unfinished trajectory on its own thread (parallel_for, per-index work only,
//               so the numbers do not depend on the thread count);
//     look      on this thread alone: frames, progress, stop, checkpoint when due (HDF5);
//   checkpoint, then finish: analyse, write the output and the summary.
//
// Under mpirun each rank advances its own trajectories and the decisions are collective; rank 0
// alone (out != nullptr) writes, after gathering the others' trajectories (fdt_ranks.hpp).
// A round ends exactly at the next checkpoint by steps or at stop_after_steps for one
// trajectory; with several, each takes an equal share of the steps to that event, so the event
// falls at the first round boundary at or after it.
// With an engine every rank runs every trajectory, one after the other (an engine decomposes its
// own work and its calls are collective) and the engine's rank 0 is the one with `out`. If the
// engine saves, checkpoints are written at fork points only (fdt_trajectory::at_fork_point):
// when one is due (steps, seconds, stop_after_steps, a signal) every trajectory first runs on to
// its next fork point (settle), the same on every rank; if it does not, none is written.
template <dynamics Dyn>
class fdt_machine {
  static constexpr bool native = fdt_detail::checkpointable<Dyn>;

 public:
  fdt_machine(std::vector<fdt_trajectory<Dyn>>& traj, run_output* out, const fdt_parameters& p, const fdt_plan& plan,
              const io::run_metadata& meta)
      : traj_(traj), out_(out), p_(p), plan_(plan), meta_(meta), team_(traj.size(), !native),
        ckpt_path_(p.checkpoint.empty() ? default_checkpoint_path(p.output) : p.checkpoint),
        health_(p.health, plan.energy_scale, "fdt"), done_(team_.steps_done(traj)),
        control_(control_options(p, out), done_, plan.total), saves_(native || saves_checkpoints(traj)) {
    run_control::install_signal_handlers();
    sum_.dt = plan.dt;
    sum_.trajectories = traj.size();
    for (const auto& s : traj.front().dynamics().state().species_table) sum_.species.push_back(s.name);
  }

  fdt_summary run() {
    checkpoint();
    while (advance()) {
      if (!look()) break;
    }
    checkpoint();
    if (sum_.interrupted) warn_interrupted();
    return finish();
  }

 private:
  static run_control::options control_options(const fdt_parameters& p, const run_output* out) {
    run_control::options o = p.control;
    o.label = "fdt";
    if (!out) o.progress_seconds = 0.0;
    return o;
  }

  // One round: every unfinished trajectory takes its share of the steps to the next event.
  // False when none was left.
  bool advance() {
    const std::size_t active = team_.active(traj_);
    if (active == 0) return false;
    const std::uint64_t share =
        std::max<std::uint64_t>(1, control_.steps_to_next_event(done_, round_steps * active) / active);
    const auto& mine = team_.mine();
    if constexpr (native) {
      parallel_for(mine.size(), [&](std::size_t i) { traj_[mine[i]].run(share, health_); });
    } else {
      for (const auto k : mine) traj_[k].run(share, health_);
    }
    done_ = team_.steps_done(traj_);
    return true;
  }

  // Between rounds: frames, progress, a stop (false: the run ends here) or a checkpoint when due.
  bool look() {
    append_frames();
    control_.report_now(done_, traj_.front().dynamics().box().strain());
    if (team_.any(run_control::stop_requested()) || control_.stop_due(done_)) {
      settle();
      sum_.interrupted = true;
      return false;
    }
    if (team_.root_says(control_.checkpoint_due_now(done_))) {
      settle();
      checkpoint();
      // An engine's settle may have run past the stop: it ends at this checkpoint.
      if (control_.stop_due(done_)) {
        sum_.interrupted = true;
        return false;
      }
    }
    return true;
  }

  void append_frames() {
    for (auto& f : traj_.front().take_frames())
      if (out_) out_->append(f.state, f.box, f.step, f.time);
  }

  // An engine that saves: every trajectory runs on to its next fork point, so that a checkpoint
  // can be written (the frames of origins completed on the way are appended).
  void settle() {
    if constexpr (!native) {
      if (!saves_) return;
      for (const auto k : team_.mine()) traj_[k].run_to_fork_point(health_);
      done_ = team_.steps_done(traj_);
      append_frames();
    }
  }

  static bool saves_checkpoints(const std::vector<fdt_trajectory<Dyn>>& traj) {
    if constexpr (native) {
      return true;
    } else {
      return traj.front().dynamics().engine().saves();
    }
  }

  [[nodiscard]] std::vector<fdt_detail::fdt_measurements> measurements() const {
    std::vector<fdt_detail::fdt_measurements> m;
    for (const auto& t : traj_) m.push_back({&t.observables(), t.position().completed});
    return m;
  }

  // Every rank checks its trajectories; rank 0 publishes the raw series and, for a native run or
  // an engine that saves, writes the checkpoint (a native run gathers every trajectory first;
  // an engine's trajectories are at fork points here: run(), look()).
  void checkpoint() {
    for (const auto k : team_.mine()) traj_[k].full_check(health_);
    if constexpr (native) team_.gather(traj_);
    // An engine's save is collective (it gathers from the engine's ranks): every rank builds the
    // checkpoint, rank 0 writes it. Natively rank 0 alone holds the gathered trajectories.
    std::optional<io::checkpoint> c;
    if (saves_ && (out_ || !native)) c = checkpoint_content();
    if (out_) {
      write_raw_series(measurements(), out_->writer(), p_);
      out_->publish();
      if (c) write_checkpoint_file(*c);
    }
    control_.checkpoint_written(done_);
  }

  [[nodiscard]] io::checkpoint checkpoint_content() const {
    io::checkpoint c;
    c.meta = meta_;
    c.seed = p_.seed;
    archive a;
    for (const auto& t : traj_) t.save(c, a);
    save_plan(plan_, a);
    if constexpr (!native) {
      a.put("fdt.backend", std::string("engine"));
      a.put_integers("fdt.engine_ranks", {static_cast<std::int64_t>(traj_.front().dynamics().engine().ranks())});
    }
    put_archive(c, a);
    store_parameters(c, "fdt", restart_key(p_));
    return c;
  }

  void write_checkpoint_file(io::checkpoint& c) {
    archive a;
    a.put_integers("output.frames", {out_->frames()});
    a.put("output.path", p_.output);
    put_archive(c, a);
    io::write_checkpoint(ckpt_path_, c);
    health_.set_last_checkpoint(ckpt_path_, traj_.front().dynamics().step_count());
  }

  void warn_interrupted() const {
    if (!out_) return;
    const std::string why = run_control::stop_signal() ? fmt::format("signal {} received", run_control::stop_signal())
                                                       : std::string("stop requested");
    if (saves_)
      spdlog::warn("fdt: {} after {} steps: checkpoint {} and output {} written; continue with --restart {}", why, done_,
                   ckpt_path_, p_.output, ckpt_path_);
    else
      spdlog::warn("fdt: {} after {} steps: the {} completed origins are analysed in {} (an engine writes no checkpoint)",
                   why, done_, traj_.front().position().completed, p_.output);
  }

  // Rank 0: the analysis, the output file, then the summary (which never names numbers its file
  // does not hold yet). Other ranks return their counts: rank 0 has the results.
  fdt_summary finish() {
    sum_.steps_total = done_;
    if (out_) {
      fdt_detail::analyse_and_write(measurements(), p_, out_->writer(), sum_);
      sum_.seconds = control_.elapsed_seconds();
      out_->finish();
      write_fdt_summary(summary_path(p_.output), sum_, p_, meta_);
    } else {
      sum_.seconds = control_.elapsed_seconds();
    }
    return sum_;
  }

  std::vector<fdt_trajectory<Dyn>>& traj_;
  run_output* out_;
  const fdt_parameters& p_;
  const fdt_plan& plan_;
  const io::run_metadata& meta_;
  const fdt_detail::fdt_team team_;
  std::string ckpt_path_;
  health_monitor health_;
  std::uint64_t done_;
  run_control control_;
  bool saves_;
  fdt_summary sum_;
};

template <dynamics Dyn>
fdt_summary fdt_loop(std::vector<fdt_trajectory<Dyn>>& traj, run_output* out, const fdt_parameters& p,
                     const fdt_plan& plan, const io::run_metadata& meta) {
  return fdt_machine<Dyn>(traj, out, p, plan, meta).run();
}

}  // namespace edwards::fdt_detail
