#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/run_control.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"

namespace edwards {

// Shear a packing at constant volume with Lees-Edwards boundaries (PHYSICS.md section 3).
struct shear_parameters {
  contact_parameters contact{};
  double shear_rate = 1e-4;
  double strain = 1.0;                // run length in strain units, unless steps > 0
  std::uint64_t steps = 0;
  double dt = 0.0;                    // 0: t_c / 50 at the packing's pressure
  std::uint64_t sample_every = 0;     // 0: about 2000 samples over the run
  std::uint64_t frame_every = 0;      // trajectory frames; 0: first and last only
  double frame_strain = 0.0;          // or a frame every this much strain (0: by frame_every)
  std::size_t profile_bins = 10;
  double transient_fraction = 0.5;    // averages in the summary skip this fraction of the run
  bool keep_velocities = false;       // else start from the linear profile v_y = rate (z - L/2)
  std::string output = "shear.h5";
  std::string checkpoint;             // "": default_checkpoint_path(output), i.e. shear.ckpt.h5
  run_control::options control{};     // progress, checkpoint cadence (steps, wall seconds)
  health_limits health{};

  void validate() const;
};

// Steps between trajectory frames at time step dt (frame_every, or frame_strain in steps; 0: none).
std::uint64_t frame_interval(const shear_parameters& p, double dt);

struct species_value {
  std::string species;
  double value = 0.0;
  double error = 0.0;  // of the mean, batch means (series_tools.hpp)
};

// Averages over the run after the transient.
struct shear_summary {
  std::uint64_t steps = 0;
  double dt = 0.0;
  double strain = 0.0;
  // sd: of the samples; error: of the mean, batch means (series_tools.hpp)
  double pressure = 0.0, pressure_sd = 0.0, pressure_error = 0.0;
  double shear_stress = 0.0;          // -sigma_yz, positive when the packing resists the shear
  double shear_stress_error = 0.0;
  double stress_ratio = 0.0;          // shear stress / pressure
  double energy = 0.0, energy_sd = 0.0, energy_error = 0.0;
  double coordination = 0.0, coordination_error = 0.0;
  std::vector<species_value> kinetic_temperature_x;
  double profile_shear_rate = 0.0;    // slope of the mean v_y(z)
  double profile_rms_deviation = 0.0; // from a linear profile, relative to rate L
  double steps_per_second = 0.0;
  bool interrupted = false;
};

std::uint64_t shear_steps(const shear_parameters& p, double dt);

// Runs the shear from a packing, writes `p.output` (H5MD trajectory + observables) and
// summary_path(p.output) (summary.json: docs/reference/summary.md), and returns the summary. A checkpoint (p.checkpoint) is written at the start, at the cadence of p.control and
// at the end; the output is published with it (run_output), so both stay readable whenever the
// process dies. On SIGINT/SIGTERM (or control.stop_after_steps) it stops after the current step,
// checkpoints, writes what it has and sets interrupted. numerical_failure (health_monitor) stops
// it without checkpointing the broken state.
shear_summary run_shear(const io::loaded_packing& start, const shear_parameters& p, io::run_metadata meta);
// Continues the run saved in `checkpoint`, bit for bit as if it had not stopped. The parameters
// that shape the run must equal the original's (std::invalid_argument names the first that
// differs); output, checkpoint path, cadence and progress may change. `meta` is this
// invocation's; the output keeps the original run's metadata and records the restart.
shear_summary resume_shear(const std::string& checkpoint, const shear_parameters& p, io::run_metadata meta);
std::string format_summary(const shear_summary& s);

// The pieces of a shear run that do not depend on the dynamics, shared by run_shear and the
// LAMMPS backend's shear (apps/edwards/shear_lammps.cpp): the observables sampled, the averages
// after the transient from their results (steps, dt, strain, steps_per_second and interrupted
// are the caller's), and /results with summary.json beside the output.
observable_set make_shear_observables(const shear_parameters& p);
void summarise_shear(shear_summary& sum, const std::vector<series>& results, const observable_set& obs,
                     const shear_parameters& p, double box_length);
// The observables' series: time series under /observables, the velocity profile under /results/series.
void write_shear_series(io::trajectory_writer& w, const observable_set& obs);
void write_shear_results(io::trajectory_writer& w, const shear_summary& sum);
void write_shear_summary(const std::string& path, const shear_summary& s, const shear_parameters& p,
                         const io::run_metadata& meta);
// The parameters a shear restart must repeat (checked against the checkpoint's, both backends).
restart_parameters shear_restart_key(const shear_parameters& p);

// Where a shear run starts and ends: fixed at the start, carried by the checkpoint (both backends).
struct shear_plan {
  double dt = 0.0;
  std::uint64_t steps = 0, every = 1, first = 0, last = 0;
  double start_time = 0.0, start_strain = 0.0, energy_scale = 0.0;
};
// The plan of a run of p from `start` (dt chosen, steps, sampling); energy_scale is the caller's
// to set, from its dynamics' first evaluation.
shear_plan make_shear_plan(const shear_parameters& p, const io::loaded_packing& start);
void save_shear_plan(const shear_plan& q, archive& a);
[[nodiscard]] shear_plan load_shear_plan(const archive& a);

}  // namespace edwards
