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
#include "edwards/protocols/sheared_system.hpp"
#include "edwards/protocols/summary.hpp"
#ifdef EDWARDS_HAVE_LAMMPS
#include "edwards/lammps/lammps_dynamics.hpp"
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

}  // namespace

int shear_with_lammps(const std::string& input, const shear_parameters& p, const std::string& restart,
                      io::run_metadata meta) {
  p.validate();
  if (!restart.empty())
    throw std::invalid_argument("--restart = " + restart +
                                " with --backend lammps (accepted: no restart; the LAMMPS backend writes no checkpoints)");
  const auto start = io::read_packing(input);
  io::validate_packing(start.state, start.box, "the starting packing");
  const double dt = choose_time_step(p.dt, start.state, start.box, p.contact);
  const std::uint64_t steps = shear_steps(p, dt);
  const std::uint64_t every = p.sample_every > 0 ? p.sample_every : std::max<std::uint64_t>(1, steps / 2000);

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
  lo.dt = dt;
  lammps_dynamics d(s, box, lo);
  d.set_clock(start.step, start.time);
  const bool root = d.rank() == 0;
  if (!root) spdlog::set_level(spdlog::level::off);

  meta.subcommand = "shear";
  record_contact(meta, p.contact);
  meta.set("shear_rate", p.shear_rate).set("dt", dt).set("steps", static_cast<std::int64_t>(steps));
  meta.set("sample_every", static_cast<std::int64_t>(every)).set("strain_start", start.box.strain());
  meta.set("backend", std::string("lammps")).set("mpi_ranks", static_cast<std::int64_t>(d.ranks()));

  observable_set obs = make_shear_observables(p);
  health_monitor health(p.health, d.totals().energy, "shear");
  std::optional<run_output> out;  // rank 0 only
  if (root) out.emplace(p.output, meta);
  if (out) out->append(d.state(), d.box(), d.step_count(), d.time());
  obs.sample(observe(d));
  run_control::options copt = p.control;
  copt.label = "shear";
  const std::uint64_t first = d.step_count(), last = first + steps;
  const std::uint64_t frame_every = frame_interval(p, dt);
  run_control control(copt, first, last);

  // Steps are run in batches up to the next sample or frame: the state is gathered only there.
  while (d.step_count() < last) {
    const auto now = d.step_count();
    std::uint64_t next = std::min(last, (now / every + 1) * every);
    if (frame_every > 0) next = std::min(next, (now / frame_every + 1) * frame_every);
    d.advance(next - now);
    if (d.step_count() % every == 0) {
      health.full_check(d.state(), d.box(), d.totals(), d.step_count());
      obs.sample(observe(d));
    }
    if (out && frame_every > 0 && d.step_count() % frame_every == 0)
      out->append(d.state(), d.box(), d.step_count(), d.time());
    if (root) control.report(d.step_count(), d.box().strain());
  }
  if (out && !out->has_frame_at(d.step_count())) out->append(d.state(), d.box(), d.step_count(), d.time());

  // The summary as run_shear computes it (shear.hpp).
  const auto results = obs.result();
  shear_summary sum;
  sum.steps = steps;
  sum.dt = dt;
  sum.strain = d.box().strain() - start.box.strain();
  summarise_shear(sum, results, obs, p, d.box().length());
  sum.steps_per_second = static_cast<double>(steps) / std::max(1e-9, control.elapsed_seconds());
  if (out) {
    write_shear_series(out->writer(), obs);
    write_shear_results(out->writer(), sum);
    out->finish();
    write_shear_summary(summary_path(p.output), sum, p, meta);
    fmt::print("{}", format_summary(sum));
    fmt::print("  backend         LAMMPS on {} MPI rank{}\n", d.ranks(), d.ranks() == 1 ? "" : "s");
    fmt::print("  output          {}\n", p.output);
  }
  return 0;
}

#endif

}  // namespace edwards::cli
