#include "edwards/protocols/fdt.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "edwards/core/parallel.hpp"
#include "edwards/core/rng.hpp"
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
#include "edwards/protocols/summary.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"
#include "edwards/protocols/sheared_system.hpp"
#include "fdt_dynamics.hpp"
#include "fdt_machine.hpp"
#include "fdt_ranks.hpp"
#include "fdt_trajectory.hpp"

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
  require_range("trajectories", static_cast<double>(trajectories), trajectories >= 1 && trajectories <= 4096,
                "[1, 4096] (independent sheared trajectories, pooled)");
  require_range("trajectory_kick", trajectory_kick, trajectory_kick >= 0.0 && trajectory_kick <= 10.0,
                "[0, 10] (sd of the decorrelating velocity, in units of shear_rate L / 2)");
  const bool axes_ok = (axes == std::vector<int>{0} || axes == std::vector<int>{2} || axes == std::vector<int>{0, 2});
  if (!axes_ok)
    throw std::invalid_argument(fmt::format("axes: {}; accepted: x, z or xz, each once and in that order (y is "
                                            "the flow direction, whose displacement carries the shear's advection)",
                                            axes_name(axes)));
  fdt_analyzer{analysis};  // validates the analysis options
  if (output.empty()) throw std::invalid_argument("output: empty file name; accepted: a path");
  control.validate();
  health.validate();
}

std::string axes_name(const std::vector<int>& axes) {
  if (axes.empty()) return "none";
  std::string n;
  for (const int a : axes) n += a == 0 ? std::string("x") : a == 1 ? "y" : a == 2 ? "z" : fmt::format("<{}>", a);
  return n;
}

std::vector<int> axes_from_name(const std::string& name) {
  if (name == "x") return {0};
  if (name == "z") return {2};
  if (name == "xz") return {0, 2};
  throw std::invalid_argument(fmt::format("axes: '{}'; accepted: x, z or xz", name));
}

namespace fdt_detail {

void save_position(const fdt_position& x, archive& a, std::size_t k) {
  a.put_integers(trajectory_key(k, "fdt.position"),
                 {static_cast<std::int64_t>(x.done), static_cast<std::int64_t>(x.transient_step),
                  static_cast<std::int64_t>(x.origin), static_cast<std::int64_t>(x.origin_taken),
                  static_cast<std::int64_t>(x.phase), static_cast<std::int64_t>(x.window_step),
                  static_cast<std::int64_t>(x.completed)});
}

fdt_position load_position(const archive& a, std::size_t k, const fdt_plan& plan, const fdt_parameters& p) {
  const auto x = a.get_integers(trajectory_key(k, "fdt.position"));
  if (x.size() != 7) throw std::invalid_argument("checkpoint: fdt.position has the wrong length");
  for (const auto v : x)
    if (v < 0) throw std::invalid_argument("checkpoint: fdt.position holds a negative count");
  fdt_position pos{static_cast<std::uint64_t>(x[0]), static_cast<std::uint64_t>(x[1]), static_cast<std::uint64_t>(x[2]),
                   static_cast<std::uint64_t>(x[3]), static_cast<std::uint64_t>(x[4]), static_cast<std::uint64_t>(x[5]),
                   static_cast<std::uint64_t>(x[6])};
  if (pos.origin > p.origins || pos.phase > p.forces.size() || pos.window_step > plan.window ||
      pos.transient_step > plan.transient)
    throw std::invalid_argument("checkpoint: fdt.position is outside the experiment's plan");
  return pos;
}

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
  r.push_back({"axes", "--axes", axes_name(p.axes)});
  r.push_back({"seed", "--seed", static_cast<std::int64_t>(p.seed)});
  r.push_back({"trajectories", "--trajectories", static_cast<std::int64_t>(p.trajectories)});
  r.push_back({"trajectory_kick", "--trajectory-kick", p.trajectory_kick});
  return r;
}

void save_plan(const fdt_plan& q, archive& a) {
  a.put_integers("fdt.plan", {static_cast<std::int64_t>(q.interval), static_cast<std::int64_t>(q.window),
                              static_cast<std::int64_t>(q.transient), static_cast<std::int64_t>(q.total)});
  Eigen::MatrixXd m(1, 2);
  m << q.dt, q.energy_scale;
  a.put("fdt.start", std::move(m));
}

}  // namespace fdt_detail

namespace {

using fdt_detail::fdt_loop;
using fdt_detail::fdt_plan;
using fdt_detail::fdt_trajectory;
using fdt_detail::restart_key;

fdt_plan load_plan(const archive& a) {
  const auto q = a.get_integers("fdt.plan");
  const auto& m = a.matrix("fdt.start", 1, 2);
  if (q.size() != 4) throw std::invalid_argument("checkpoint: fdt.plan has the wrong length");
  for (const auto v : q)
    if (v < 0) throw std::invalid_argument("checkpoint: fdt.plan holds a negative count");
  fdt_plan plan{m(0, 0), m(0, 1), static_cast<std::uint64_t>(q[0]), static_cast<std::uint64_t>(q[1]),
                static_cast<std::uint64_t>(q[2]), static_cast<std::uint64_t>(q[3])};
  if (plan.interval == 0 || plan.window == 0) throw std::invalid_argument("checkpoint: fdt.plan has an empty window");
  return plan;
}


// Trajectory k >= 1 starts from the same packing with a random velocity added to the streaming
// profile: Gaussian, sd trajectory_kick * shear_rate * L / 2 per component, keyed by (seed, k,
// grain id), with the total momentum left unchanged (a net momentum would drift forever: only
// inter-grain forces act). The sheared dynamics is chaotic, so this difference grows, and the
// transient's strain erases the memory of the common start (docs/tutorial.md, "Independent
// trajectories").
template <contact_law Law>
sheared_dynamics<Law> start_trajectory(const io::loaded_packing& start, const fdt_parameters& p, const fdt_plan& plan,
                                       const Law& law, std::size_t k) {
  lees_edwards_box box = start.box;
  box.set_shear_rate(p.shear_rate);
  auto md = make_sheared_dynamics(start.state, box, law, plan.dt);
  md.set_clock(start.step, start.time);
  md.state().v.setZero();
  md.state().w.setZero();
  md.impose_streaming_profile();
  if (k > 0 && p.trajectory_kick > 0.0) {
    auto& s = md.state();
    const counter_rng rng(p.seed);
    const double sd = p.trajectory_kick * p.shear_rate * box.length() / 2.0;
    Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
    double mass = 0.0;
    Eigen::Matrix3Xd kick(3, s.n());
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const auto z = rng.normal4(k, static_cast<std::uint64_t>(s.id[static_cast<std::size_t>(i)]), rng_stream::trajectory_kick);
      kick.col(i) = sd * Eigen::Vector3d(z.z[0], z.z[1], z.z[2]);
      momentum += s.mass(i) * kick.col(i);
      mass += s.mass(i);
    }
    for (Eigen::Index i = 0; i < s.n(); ++i) s.v.col(i) += kick.col(i) - momentum / mass;
  }
  md.compute_forces();
  return md;
}

// The rank count in the metadata (1 without mpirun), and a word on idle ranks.
void record_ranks(io::run_metadata& meta, const char* key, const fdt_parameters& p) {
  const auto& g = ranks();
  meta.set(key, static_cast<std::int64_t>(g.size()));
  if (g.root() && g.size() > p.trajectories)
    spdlog::warn("fdt: {} MPI ranks for {} trajector{}: {} no trajectory and wait{} (--trajectories {} uses every rank)",
                 g.size(), p.trajectories, p.trajectories == 1 ? "y" : "ies",
                 g.size() - p.trajectories == 1 ? fmt::format("rank {} has", p.trajectories)
                                                : fmt::format("ranks {} to {} have", p.trajectories, g.size() - 1),
                 g.size() - p.trajectories == 1 ? "s" : "", g.size());
}

// The step counts of a run of p on `start`.
fdt_plan plan_of(const io::loaded_packing& start, const fdt_parameters& p) {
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
  const double total = static_cast<double>(p.trajectories) *
                       (static_cast<double>(plan.transient) + static_cast<double>(p.origins) *
                                                                  static_cast<double>(plan.window) *
                                                                  static_cast<double>(p.forces.size() + 1));
  require_range("origins", static_cast<double>(p.origins), total <= max_run_steps,
                fmt::format("a run of at most {:g} steps in all (this one: {:g})", max_run_steps, total));
  plan.total = p.trajectories * plan.per_trajectory(p.origins, p.forces.size());
  return plan;
}

void record_run(io::run_metadata& meta, const fdt_parameters& p, const fdt_plan& plan) {
  meta.subcommand = "fdt";
  meta.seed = p.seed;
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", plan.dt).set("transient_steps", static_cast<std::int64_t>(plan.transient));
  meta.set("origins", static_cast<std::int64_t>(p.origins)).set("window_steps", static_cast<std::int64_t>(plan.window));
  meta.set("sample_interval", static_cast<std::int64_t>(plan.interval)).set("lags", static_cast<std::int64_t>(p.lags));
  meta.set("twin", static_cast<std::int64_t>(p.twin)).set("einstein_factor", p.analysis.einstein_factor);
  meta.set("control_variate", static_cast<std::int64_t>(p.control_variate)).set("axes", axes_name(p.axes));
  meta.set("trajectories", static_cast<std::int64_t>(p.trajectories)).set("trajectory_kick", p.trajectory_kick);
  meta.set("fixed_window_fraction", p.analysis.window.min_fraction);
  meta.set("fit_t_min", p.analysis.window.t_min.value_or(0.0));  // 0: the rule of fdt_analyzer.hpp
  for (std::size_t j = 0; j < p.forces.size(); ++j) meta.set(fmt::format("force_{}", j), p.forces[j]);
}

}  // namespace

fdt_summary run_fdt(const io::loaded_packing& start, const fdt_parameters& p, io::run_metadata meta) {
  p.validate();
  io::validate_packing(start.state, start.box, "the starting packing");
  fdt_plan plan = plan_of(start, p);
  record_run(meta, p, plan);
  record_ranks(meta, "mpi_ranks", p);

  return with_contact_law(p.contact, [&](auto law) {
    using law_t = decltype(law);
    std::vector<fdt_trajectory<sheared_dynamics<law_t>>> traj;
    traj.reserve(p.trajectories);
    for (std::size_t k = 0; k < p.trajectories; ++k) {
      traj.emplace_back(k, start_trajectory(start, p, plan, law, k), p, plan);
      if (k == 0) plan.energy_scale = traj.front().dynamics().totals().energy;
    }
    std::optional<run_output> out;  // rank 0 only
    if (ranks().root()) {
      const auto& md = traj.front().dynamics();
      out.emplace(p.output, meta).append(md.state(), md.box(), md.step_count(), md.time());
    }
    return fdt_loop(traj, out ? &*out : nullptr, p, plan, meta);
  });
}

fdt_summary run_fdt(const io::loaded_packing& start, const fdt_parameters& p, io::run_metadata meta,
                    const fdt_engine_factory& engine) {
  p.validate();
  if (!engine.start) throw std::logic_error("fdt: the engine '" + engine.name + "' has no start function");
  io::validate_packing(start.state, start.box, "the starting packing");
  fdt_plan plan = plan_of(start, p);
  record_run(meta, p, plan);
  meta.set("backend", engine.name);

  using fdt_detail::engine_dynamics;
  std::vector<fdt_trajectory<engine_dynamics>> traj;
  traj.reserve(p.trajectories);
  for (std::size_t k = 0; k < p.trajectories; ++k) {
    // The native start (profile, kick) handed over: the engine computes its own forces.
    auto e = with_contact_law(p.contact, [&](auto law) {
      const auto md = start_trajectory(start, p, plan, law, k);
      return engine.start(md.state(), md.box(), p.contact, plan.dt, md.step_count(), md.time());
    });
    traj.emplace_back(k, engine_dynamics(std::move(e)), p, plan);
    if (k == 0) plan.energy_scale = traj.front().dynamics().totals().energy;
  }
  const auto& first = traj.front().dynamics();
  require_range("stop_after_steps", static_cast<double>(p.control.stop_after_steps),
                p.control.stop_after_steps == 0 || first.engine().saves(),
                fmt::format("0 with the {} engine (it writes no checkpoint to continue from)", engine.name));
  meta.set("mpi_ranks", static_cast<std::int64_t>(first.engine().ranks()));
  std::optional<run_output> out;  // the engine's rank 0 only
  if (first.engine().rank() == 0)
    out.emplace(p.output, meta).append(first.state(), first.box(), first.step_count(), first.time());
  return fdt_loop(traj, out ? &*out : nullptr, p, plan, meta);
}

fdt_summary resume_fdt(const std::string& checkpoint, const fdt_parameters& p, io::run_metadata meta) {
  p.validate();
  const auto c = io::read_checkpoint(checkpoint);
  check_parameters(c, checkpoint, "fdt", restart_key(p));
  const archive a = archive_of(c);
  if (a.contains("fdt.backend"))
    throw std::invalid_argument("--restart " + checkpoint +
                                ": written by fdt with an engine (--backend lammps) (accepted: a native fdt checkpoint; "
                                "continue it with the same --backend)");
  const fdt_plan plan = load_plan(a);
  auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);
  record_ranks(restarted.meta, "restart_mpi_ranks", p);
  return with_contact_law(p.contact, [&](auto law) {
    using law_t = decltype(law);
    const auto md = restore_dynamics(c, law);
    std::vector<fdt_trajectory<sheared_dynamics<law_t>>> traj;
    traj.reserve(p.trajectories);
    for (std::size_t k = 0; k < p.trajectories; ++k) {
      traj.emplace_back(k, md, p, plan);
      traj.back().restore(a);
    }
    std::optional<run_output> out;  // rank 0 only
    if (ranks().root()) out.emplace(p.output, restarted.meta, restarted.frames, restarted.source);
    std::uint64_t done = 0;
    for (const auto& t : traj) done += t.position().done;
    spdlog::info("fdt: restarting from {} after {} of {} steps", checkpoint, done, plan.total);
    return fdt_loop(traj, out ? &*out : nullptr, p, plan, restarted.meta);
  });
}

fdt_summary resume_fdt(const std::string& checkpoint, const fdt_parameters& p, io::run_metadata meta,
                       const fdt_engine_factory& engine) {
  p.validate();
  if (!engine.restore)
    throw std::invalid_argument("--restart " + checkpoint + " with the " + engine.name +
                                " engine (accepted: an engine that writes checkpoints)");
  // Every rank reads the checkpoint (the engine's ranks all build its restored instance).
  const auto c = io::read_checkpoint(checkpoint);
  check_parameters(c, checkpoint, "fdt", restart_key(p));
  const archive a = archive_of(c);
  if (!a.contains("fdt.backend"))
    throw std::invalid_argument("--restart " + checkpoint + ": a native fdt checkpoint (accepted: one written by fdt --backend " +
                                engine.name + "; continue it without --backend)");
  const fdt_plan plan = load_plan(a);
  auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);

  using fdt_detail::engine_dynamics;
  std::vector<fdt_trajectory<engine_dynamics>> traj;
  traj.reserve(p.trajectories);
  for (std::size_t k = 0; k < p.trajectories; ++k) {
    auto e = engine.restore(c.state, a, fdt_detail::trajectory_key(k, "engine"), p.contact, plan.dt);
    traj.emplace_back(k, engine_dynamics(std::move(e)), p, plan);
    traj.back().restore(a);
  }
  const auto& first = traj.front().dynamics();
  const auto saved_ranks = a.get_integers("fdt.engine_ranks");
  const auto now = static_cast<std::int64_t>(first.engine().ranks());
  restarted.meta.set("restart_mpi_ranks", now);
  std::optional<run_output> out;  // the engine's rank 0 only
  if (first.engine().rank() == 0) {
    if (saved_ranks.size() == 1 && saved_ranks[0] != now)
      spdlog::warn("fdt: {} was written on {} MPI ranks, this restart runs on {}: it continues the run, but not bit for "
                   "bit (the engine's domain decomposition orders its sums)", checkpoint, saved_ranks[0], now);
    out.emplace(p.output, restarted.meta, restarted.frames, restarted.source);
    std::uint64_t done = 0;
    for (const auto& t : traj) done += t.position().done;
    spdlog::info("fdt: restarting from {} after {} of {} steps ({} backend)", checkpoint, done, plan.total, engine.name);
  }
  return fdt_loop(traj, out ? &*out : nullptr, p, plan, restarted.meta);
}

}  // namespace edwards
