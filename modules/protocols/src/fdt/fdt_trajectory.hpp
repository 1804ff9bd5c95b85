#pragma once
// Internals of run_fdt (not installed): one sheared trajectory of the Einstein-relation
// experiment as a small state machine with named steps, its observables and its checkpoint.
// Trajectories are independent of each other, so run_fdt advances them on all threads; only the
// main thread touches HDF5.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "edwards/core/parallel.hpp"
#include "edwards/core/ranks.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/kinetic_temperature.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/observables/response.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/run_control.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "fdt_analysis.hpp"
#include "fdt_dynamics.hpp"

namespace edwards::fdt_detail {

// The step counts of the experiment, fixed at the start and carried by the checkpoint.
struct fdt_plan {
  double dt = 0.0, energy_scale = 0.0;
  std::uint64_t interval = 1, window = 1, transient = 0;
  std::uint64_t total = 0;  // steps of all trajectories together, branches included
  [[nodiscard]] std::uint64_t per_trajectory(std::size_t origins, std::size_t forces) const {
    return transient + origins * window * (forces + 1);
  }
};

// Where one trajectory stands, between two steps.
struct fdt_position {
  std::uint64_t done = 0;            // steps taken by this trajectory, branches included
  std::uint64_t transient_step = 0;  // steps of the transient taken
  std::uint64_t origin = 0;          // the current origin k
  std::uint64_t origin_taken = 0;    // 1: origin k is in the observables
  std::uint64_t phase = 0;           // < forces: branch of force `phase`; = forces: the unperturbed window
  std::uint64_t window_step = 0;     // steps of the current phase taken
  std::uint64_t completed = 0;       // origins with every window complete
};

// The named steps. Bookkeeping steps (take_origin, start_branch, end_branch, end_origin) take
// no time step; the others advance one dynamics by one step.
enum class fdt_step { transient, take_origin, start_branch, branch, end_branch, unperturbed, end_origin, finished };

[[nodiscard]] inline fdt_step next_step(const fdt_position& x, const fdt_plan& q, std::size_t origins,
                                        std::size_t forces, bool branch_exists) {
  if (x.transient_step < q.transient) return fdt_step::transient;
  if (x.origin >= origins) return fdt_step::finished;
  if (!x.origin_taken) return fdt_step::take_origin;
  if (x.phase < forces) {
    if (x.window_step == q.window) return fdt_step::end_branch;
    return branch_exists ? fdt_step::branch : fdt_step::start_branch;
  }
  return x.window_step == q.window ? fdt_step::end_origin : fdt_step::unperturbed;
}

// A branch exists between steps while a perturbed window is under way.
[[nodiscard]] inline bool branch_active(const fdt_position& x, std::size_t forces) {
  return x.origin_taken && x.phase < forces && x.window_step > 0;
}

// An independent 64-bit seed drawn from (seed, key) on one of rng_stream's streams.
[[nodiscard]] inline std::uint64_t drawn_seed(std::uint64_t seed, std::uint64_t key, std::uint64_t stream) {
  const auto u = counter_rng(seed).uniform4(key, 0, stream);
  return static_cast<std::uint64_t>(u.u[0] * 0x1.0p53) ^ (static_cast<std::uint64_t>(u.u[1] * 0x1.0p53) << 11);
}

// The sign seed of trajectory k: the run's seed for k = 0 (one trajectory is the protocol of a
// single run, unchanged), an independent draw keyed by (seed, k) otherwise.
[[nodiscard]] inline std::uint64_t trajectory_seed(std::uint64_t seed, std::size_t k) {
  return k == 0 ? seed : drawn_seed(seed, k, rng_stream::trajectory_seed);
}

// Checkpoint keys: trajectory 0 keeps the keys of a single-trajectory run.
[[nodiscard]] inline std::string trajectory_key(std::size_t k, const std::string& name) {
  return k == 0 ? name : fmt::format("t{}.{}", k, name);
}

// The sign seed of axis a of a trajectory whose seed is `seed`: the seed itself for x (a one-axis
// run unchanged), an independent draw keyed by (seed, axis) for z, so the axes' signs are independent.
[[nodiscard]] inline std::uint64_t axis_seed(std::uint64_t seed, int axis) {
  return axis == 0 ? seed : drawn_seed(seed, static_cast<std::uint64_t>(axis), rng_stream::axis_signs);
}

// Per force and axis: the observables of its perturbed branches (and, for twins, of the unperturbed run).
struct axis_channel {
  int axis;
  msd displacement;
  response perturbed;
  response unperturbed;  // twin runs only: same signs, measured on the unforced trajectory
};
struct force_channel {
  double force;
  std::vector<axis_channel> axes;  // in the order of fdt_parameters::axes
};

// Everything one trajectory measures, as one value that the checkpoint saves and restores.
struct fdt_observables {
  observable_set background;
  std::vector<msd> twin_msd;  // per axis
  std::vector<force_channel> channels;

  fdt_observables(const fdt_parameters& p, const fdt_plan& plan, std::uint64_t seed) {
    background.add(energy{});
    background.add(kinetic_temperature{});
    background.add(pressure_tensor{});
    for (const int a : p.axes) twin_msd.emplace_back(plan.interval, p.lags, a);
    for (double f : p.forces) {
      force_channel c{f, {}};
      for (const int a : p.axes)
        c.axes.push_back({a, msd(plan.interval, p.lags, a), response(f, axis_seed(seed, a), plan.interval, p.lags, a),
                          response(f, axis_seed(seed, a), plan.interval, p.lags, a)});
      channels.push_back(std::move(c));
    }
  }
  void save(archive& a, std::size_t k) const {
    background.save(a, trajectory_key(k, "bg"));
    for (const auto& t : twin_msd) t.save(a, trajectory_key(k, "twin") + axis_key(t.axis()));
    for (std::size_t j = 0; j < channels.size(); ++j)
      for (const auto& c : channels[j].axes) {
        const auto key = trajectory_key(k, fmt::format("f{}", j)) + axis_key(c.axis);
        c.displacement.save(a, key + ".msd");
        c.perturbed.save(a, key + ".perturbed");
        c.unperturbed.save(a, key + ".unperturbed");
      }
  }
  void restore(const archive& a, std::size_t k) {
    background.restore(a, trajectory_key(k, "bg"));
    for (auto& t : twin_msd) t.restore(a, trajectory_key(k, "twin") + axis_key(t.axis()));
    for (std::size_t j = 0; j < channels.size(); ++j)
      for (auto& c : channels[j].axes) {
        const auto key = trajectory_key(k, fmt::format("f{}", j)) + axis_key(c.axis);
        c.displacement.restore(a, key + ".msd");
        c.perturbed.restore(a, key + ".perturbed");
        c.unperturbed.restore(a, key + ".unperturbed");
      }
  }
};

void save_position(const fdt_position& x, archive& a, std::size_t k);
[[nodiscard]] fdt_position load_position(const archive& a, std::size_t k, const fdt_plan& plan, const fdt_parameters& p);

// What the analysis takes of one trajectory.
struct fdt_measurements {
  const fdt_observables* observables;
  std::uint64_t completed;  // origins with every window complete
};
// Every raw series (fdt_results.cpp): trajectory 0 under the names of a single run, trajectory
// k >= 1 with the prefix "t<k>_". Main thread only (HDF5).
void write_raw_series(const std::vector<fdt_measurements>& m, io::trajectory_writer& w, const fdt_parameters& p);
// The pooled analysis per force, the per-trajectory analyses, the background means; into the
// file's /results and the summary.
void analyse_and_write(const std::vector<fdt_measurements>& m, const fdt_parameters& p, io::trajectory_writer& w,
                       fdt_summary& sum);

// A frame of the unperturbed trajectory at the end of an origin, kept for the main thread.
struct pending_frame {
  particle_state state;
  lees_edwards_box box;
  std::uint64_t step;
  double time;
};

// Dyn: sheared_dynamics<Law> (the native engine) or engine_dynamics (fdt_engine); what differs
// between them is in fdt_dynamics.hpp.
template <dynamics Dyn>
class fdt_trajectory {
 public:
  fdt_trajectory(std::size_t index, Dyn md, const fdt_parameters& p, const fdt_plan& plan)
      : index_(index), p_(&p), plan_(&plan), md_(std::move(md)), ob_(p, plan, trajectory_seed(p.seed, index)) {
    // The trajectories of this rank already share its threads (fdt_loop): each contact loop takes
    // its share. The numbers do not depend on it (pair_block_count).
    const auto here = items_of_rank(p.trajectories, ranks().rank(), ranks().size()).size();
    const auto share = thread_count() / static_cast<unsigned>(std::max<std::size_t>(1, here));
    share_threads(md_, std::max(1u, share));
  }

  [[nodiscard]] fdt_step next() const {
    return next_step(pos_, *plan_, p_->origins, p_->forces.size(), branch_.has_value());
  }
  [[nodiscard]] bool finished() const { return next() == fdt_step::finished; }

  // Advances by up to `steps` time steps (bookkeeping steps are free); returns early when
  // finished or, natively, when a stop was requested (signal), between two steps. An engine
  // runs its whole share: its ranks must take the same steps, so they agree on a stop between
  // rounds (fdt_loop).
  void run(std::uint64_t steps, const health_monitor& health) {
    for (std::uint64_t n = 0; n < steps && !finished(); ++n) {
      if (checkpointable<Dyn> && run_control::stop_requested()) return;
      tick(health);
    }
  }

  // One time step, with the bookkeeping due before it and after it (so that between ticks the
  // position is canonical: a finished window is closed at once).
  void tick(const health_monitor& health) {
    for (;;) {
      const auto s = next();
      if (s == fdt_step::take_origin) take_origin();
      else if (s == fdt_step::start_branch) start_branch();
      else break;
    }
    switch (next()) {
      case fdt_step::transient:
        advance(md_, health);
        ++pos_.transient_step;
        break;
      case fdt_step::branch: branch_step(health); break;
      case fdt_step::unperturbed: unperturbed_step(health); break;
      default: return;
    }
    if (next() == fdt_step::end_branch) end_branch();
    else if (next() == fdt_step::end_origin) end_origin();
  }

  // Where an engine's trajectory can be saved exactly: its next dynamics is a fork of md_ made at
  // this step (take_origin renews md_, start_branch forks it), or md_ is itself a fork that has
  // not stepped (before the first step: the factory's start is a fork; between the windows of
  // an origin: renewed at take_origin). Between ticks that is: no window under way, and the
  // transient not begun or complete. A restart makes md_ from the saved fork data, which is
  // what fork() makes it from: the run continues from the same fork input. Always true natively.
  [[nodiscard]] bool at_fork_point() const {
    if constexpr (checkpointable<Dyn>) return true;
    return pos_.window_step == 0 && (pos_.transient_step == 0 || pos_.transient_step == plan_->transient);
  }
  // Ticks on to the next fork point (none if at one).
  void run_to_fork_point(const health_monitor& health) {
    while (!at_fork_point()) tick(health);
  }

  void save(io::checkpoint& c, archive& a) const {
    if constexpr (!checkpointable<Dyn>) {
      save_engine(c, a);
    } else {
      save_native(c, a);
    }
  }
  void restore(const archive& a) {
    if constexpr (!checkpointable<Dyn>) {
      restore_engine(a);
    } else {
      restore_native(a);
    }
  }

  void full_check(const health_monitor& health) const {
    if (branch_) health.full_check(branch_->state(), branch_->box(), branch_->totals(), branch_->step_count());
    health.full_check(md_.state(), md_.box(), md_.totals(), md_.step_count());
  }

  [[nodiscard]] std::size_t index() const { return index_; }
  [[nodiscard]] const Dyn& dynamics() const { return md_; }
  [[nodiscard]] const fdt_observables& observables() const { return ob_; }
  [[nodiscard]] const fdt_position& position() const { return pos_; }
  [[nodiscard]] std::vector<pending_frame> take_frames() { return std::exchange(frames_, {}); }

 private:
  void save_native(io::checkpoint& c, archive& a) const {
    if (index_ == 0) save_dynamics(md_, c);
    else save_dynamics(md_, a, trajectory_key(index_, "md"));
    if (branch_) save_dynamics(*branch_, a, trajectory_key(index_, "branch"));
    ob_.save(a, index_);
    save_position(pos_, a, index_);
  }
  // Trajectory k >= 1 from a copy of trajectory 0's dynamics; every trajectory's branch and observables.
  void restore_native(const archive& a) {
    pos_ = load_position(a, index_, *plan_, *p_);
    if (index_ > 0) restore_dynamics(md_, a, trajectory_key(index_, "md"));
    branch_.reset();
    if (branch_active(pos_, p_->forces.size())) {
      branch_.emplace(md_);
      restore_dynamics(*branch_, a, trajectory_key(index_, "branch"));
    }
    ob_.restore(a, index_);
  }

  // An engine's trajectory at a fork point: the engine's fork data, the observables, the position
  // (no branch exists there). Trajectory 0 also fills the checkpoint's packing (what read_packing
  // and the restart's base state come from).
  void save_engine(io::checkpoint& c, archive& a) const {
    if (!at_fork_point() || branch_)
      throw std::logic_error(fmt::format("fdt: trajectory {} saved off a fork point (window step {})", index_,
                                         pos_.window_step));
    if (index_ == 0) {
      c.state = md_.state();
      c.box = md_.box();
      c.step = md_.step_count();
      c.time = md_.time();
      c.dt = md_.dt();
    }
    md_.engine().save(a, trajectory_key(index_, "engine"));
    ob_.save(a, index_);
    save_position(pos_, a, index_);
  }
  // md_ was made from the saved fork data (resume_fdt with the engine's factory); the rest here.
  void restore_engine(const archive& a) {
    pos_ = load_position(a, index_, *plan_, *p_);
    if (!at_fork_point())
      throw std::invalid_argument(fmt::format("checkpoint: trajectory {} is at window step {} (accepted: 0, an engine's "
                                              "checkpoint is written between windows)", index_, pos_.window_step));
    branch_.reset();
    ob_.restore(a, index_);
  }

  void advance(Dyn& dyn, const health_monitor& health) {
    dyn.step();
    ++pos_.done;
    check_after_step(health, dyn);
  }

  // t_w: the unperturbed state becomes origin k of every observable.
  void take_origin() {
    renew_at_origin(md_);
    const auto o = observe(md_);
    if (p_->twin)
      for (auto& t : ob_.twin_msd) t.add_origin(o);
    for (auto& f : ob_.channels)
      for (auto& c : f.axes) {
        c.displacement.add_origin(o);
        c.perturbed.add_origin(o);
        if (p_->twin) c.unperturbed.add_origin(o);
      }
    pos_.origin_taken = 1;
    pos_.phase = 0;
    pos_.window_step = 0;
  }

  // The force acts from t_w on a branch of the unperturbed state (fdt_dynamics.hpp: perturb),
  // along every axis at once, each with its own signs.
  void start_branch() {
    auto& f = ob_.channels[pos_.phase];
    branch_.emplace(branch_of(md_));
    std::vector<perturbed_axis> axes;
    for (const auto& c : f.axes) axes.push_back({c.axis, c.perturbed.signs(pos_.origin)});
    perturb(*branch_, f.force, std::move(axes));
  }

  void branch_step(const health_monitor& health) {
    advance(*branch_, health);
    if (++pos_.window_step % plan_->interval == 0) {
      const auto o = observe(*branch_);
      for (auto& c : ob_.channels[pos_.phase].axes) {
        c.displacement.sample(o);
        c.perturbed.sample(o);
      }
    }
  }

  void end_branch() {
    branch_.reset();
    ++pos_.phase;
    pos_.window_step = 0;
  }

  void unperturbed_step(const health_monitor& health) {
    advance(md_, health);
    if (++pos_.window_step % plan_->interval == 0) {
      const auto o = observe(md_);
      ob_.background.sample(o);
      if (p_->twin) {
        for (auto& t : ob_.twin_msd) t.sample(o);
        for (auto& f : ob_.channels)
          for (auto& c : f.axes) c.unperturbed.sample(o);
      }
    }
  }

  // The unperturbed window is complete: the origin is done; trajectory 0 leaves a frame.
  void end_origin() {
    ++pos_.completed;
    if (index_ == 0) frames_.push_back({md_.state(), md_.box(), md_.step_count(), md_.time()});
    ++pos_.origin;
    pos_.origin_taken = 0;
    pos_.phase = 0;
    pos_.window_step = 0;
  }

  std::size_t index_;
  const fdt_parameters* p_;
  const fdt_plan* plan_;
  Dyn md_;
  std::optional<Dyn> branch_;
  fdt_observables ob_;
  fdt_position pos_;
  std::vector<pending_frame> frames_;
};

}  // namespace edwards::fdt_detail
