#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "edwards/analysis/fdt_analyzer.hpp"
#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/state.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/observables/archive.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/run_control.hpp"

namespace edwards {

// The Einstein-relation experiment (paper Figs. 1 and 2, PHYSICS.md section 5).
//
// Protocol. The packing is sheared for a transient; then, for each of `origins` time origins t_w
// taken along one unperturbed sheared trajectory, the state at t_w is copied into one branch per
// force amplitude f. In a branch the force f eps_i along x (eps_i = +-1, balanced per species)
// acts from t_w on, and the branch records B_s(t - t_w) and chi_s(t - t_w) on `lags` lags up to
// `window_strain` / rate. The unperturbed trajectory then advances by the same window to the next
// origin, so origins are independent states of the unperturbed dynamics and no branch feeds a
// perturbed state into the next.
//
// Twin runs (`twin`): the unperturbed trajectory records B and, with each force's signs, the
// displacement <eps_i (x_i - x_i(t_w))> / f of the unforced grains; chi is then the perturbed
// minus the unperturbed value. Both runs start from the same state with the same (deterministic)
// dynamics, so the difference removes the zero-mean noise of the direct estimator until chaos
// decorrelates the twins; it changes nothing in expectation.
//
// Independent trajectories (`trajectories` K). The protocol above runs K times, each trajectory
// from the same packing with its own transient, its own signs (seed keyed by the trajectory
// index; trajectory 0 uses `seed` itself, so K = 1 is the single-trajectory run) and, for
// k >= 1, a small random velocity added at the start (`trajectory_kick`, a fraction of the
// streaming velocity shear_rate L / 2, momentum-free) that the chaotic sheared dynamics
// amplifies; the transient's strain then erases the common start. Trajectories run on all
// threads (parallel_for; the numbers do not depend on the thread count). The per-origin B and
// chi of all trajectories are pooled, and the jackknife is done both over origins and over
// trajectories (fdt_analyzer.hpp: the headline error is over trajectories when K >= 4). Each
// trajectory is analysed alone as well (the scatter of those estimates against their own
// jackknife errors tests the error bars). Checkpoints hold every trajectory (its dynamics,
// branch, observables and position) and are written between rounds of at most 2048 steps per
// trajectory; with K >= 2 a stop after N steps or a checkpoint every N steps falls at the first
// round boundary at or after N steps in all (exact for K = 1). A restart is bit for bit either way.
//
// Under `mpirun -np P` (edwards::ranks(), core/ranks.hpp) trajectory k advances on rank k mod P
// in the same rounds, and rank 0 gathers the others before every checkpoint and the analysis and
// alone writes the output, the checkpoint and the summary: the same numbers as on one process,
// and a restart on any rank count. On the other ranks run_fdt returns only the counts (steps,
// interrupted); rank 0's summary holds the results.
struct fdt_parameters {
  contact_parameters contact{};
  double shear_rate = 1e-4;
  double dt = 0.0;
  double transient_strain = 1.0;     // "a transient of order 1 / gammadot"
  std::size_t origins = 30;          // the paper's 30 "temporal realizations"
  double window_strain = 1.0;        // duration of each origin's measurement, in strain
  std::size_t lags = 100;            // samples per window
  std::vector<double> forces = {1.7e-5, 2.6e-5};
  bool twin = false;
  // The axes of the force and of B and chi: {0}, x (the paper's: vorticity, no mean flow), or
  // {0, 2}, x and z at once (z: the gradient direction, no mean flow either), each axis with its
  // own balanced signs in the same branches. With two axes each species' headline T_dyn is fitted
  // to the mean of its x and z curves (twice the data for the same steps, if the two axes share
  // one temperature), each axis is analysed alone beside it ("<species>_x", "<species>_z"), and
  // T_z / T_x is the isotropy test. y, the flow direction, is refused: its displacement carries
  // the shear's advection of the z fluctuations. {2} alone is accepted (z only).
  std::vector<int> axes = {0};
  // Twins only: chi = chi_pert - beta(t) chi_unpert with the variance-minimising beta(t) in
  // [0, 1] per lag (a control variate; fdt_results.cpp) instead of beta = 1. Changes the
  // analysis only, not the run.
  bool control_variate = false;
  std::uint64_t seed = 1;            // signs eps_i, and the kicks of trajectories k >= 1
  std::size_t trajectories = 1;      // independent sheared trajectories, pooled
  double trajectory_kick = 0.1;      // sd of the decorrelating velocity of trajectory k >= 1, / (shear_rate L / 2)
  fdt_options analysis{};
  std::string output = "fdt.h5";
  std::string checkpoint;            // "": default_checkpoint_path(output), i.e. fdt.ckpt.h5
  run_control::options control{};    // progress, checkpoint cadence (steps counted over all branches)
  health_limits health{};

  void validate() const;
};

struct fdt_force_result {
  double force = 0.0;
  // With two axes fdt's components are the species (the axes' mean curves, the headline) and
  // then every species per axis, "<species>_x" then "<species>_z"; one axis: the species only.
  fdt_result fdt;                       // all trajectories pooled
  std::vector<fdt_result> trajectories;  // each trajectory alone (K >= 2, those with >= 2 origins)
  std::vector<fdt_result> runs;          // pool_fdt only: each input run alone
  // pool_fdt with at least 4 runs: the headline `fdt` deletes one run at a time (its groups are
  // the runs), since trajectories of one packing share that packing's offset of T_dyn, which a
  // trajectory jackknife cannot see (docs/tutorial.md 3, "Errors over packings"); the same rows
  // grouped by trajectory beside it. Present exactly when the groups are the runs.
  std::optional<fdt_result> by_trajectory;
  // pool_fdt only: the input runs that ran this force, over which alone it is pooled (runs may
  // differ in their forces); 0 in run_fdt. The groups are the runs when it is 4 or more.
  std::size_t pooled_runs = 0;
  [[nodiscard]] bool groups_are_runs() const { return by_trajectory.has_value(); }
};

// "x" or "z", the names of the measurement axes; "xz" for both.
[[nodiscard]] std::string axes_name(const std::vector<int>& axes);
// Its inverse for the accepted names x, z and xz; anything else is std::invalid_argument.
[[nodiscard]] std::vector<int> axes_from_name(const std::string& name);
// What a two-axis run adds at one force (both empty unless the run had x and z): the species
// ratio T_first / T_second along each axis alone, and per species the isotropy test T_z / T_x
// with the z-score of its distance from 1. Every ratio is a jackknife over the same deletions, so
// the correlation of the two axes (the same branches) is counted. The HDF5 attributes, summary.json
// and the printed summary all take their numbers from here.
struct axis_comparison {
  std::string species;
  double ratio = 0.0, ratio_error = 0.0, z = 0.0;
  bool agree = true;  // within 2 sigma
};
struct axis_results {
  std::vector<std::pair<std::string, resampled_estimate>> species_ratio;  // ("x", ...), ("z", ...)
  std::vector<axis_comparison> isotropy;
};
[[nodiscard]] axis_results analyse_axes(const fdt_force_result& fr, const std::vector<std::string>& species);

// The error test of one species at one force: the scatter of the T_dyn of independent analyses
// (each trajectory alone, or each run alone) against their own jackknife errors. scatter /
// rms_error near 1 when the error bars are right.
struct trajectory_scatter {
  std::size_t count = 0;
  double mean = 0.0, scatter = 0.0, rms_error = 0.0;  // scatter: sample sd of the K estimates
};
[[nodiscard]] trajectory_scatter scatter_of(const std::vector<fdt_result>& alone, std::size_t component);

struct fdt_summary {
  std::vector<std::string> species;
  std::size_t trajectories = 1;
  std::size_t runs = 0;  // pool_fdt: the runs pooled (0: one run, run_fdt)
  std::vector<fdt_force_result> per_force;
  std::vector<double> kinetic_temperature_x;      // per species, over the unperturbed trajectory
  std::vector<double> kinetic_temperature_x_error;  // batch-means errors (fdt_results.cpp)
  std::vector<double> kinetic_temperature_3d;
  double energy_mean = 0.0, energy_sd = 0.0;      // elastic energy during shear (unperturbed)
  double energy_error = 0.0;                      // of the mean, batch means
  double pressure = 0.0, pressure_error = 0.0;
  std::uint64_t steps_total = 0;
  double dt = 0.0;
  double seconds = 0.0;
  bool interrupted = false;
};

// Independent fdt runs pooled into one analysis (`edwards pool`): every origin of every
// trajectory of every run, grouped by trajectory (so the headline error is over trajectories of
// all the runs), through the same twin difference and analyzer as run_fdt, so that one input
// gives its run's own numbers. Each run alone and each trajectory alone are analysed too: the
// scatter of the runs' T_dyn against their own errors tests the error bars across independent
// packings and seeds (fdt_force_result::runs). The runs must share the protocol (contact law,
// rate, dt to 1e-3, window, lags, axes, species, twin, control variate, Einstein factor, fit
// window); an interrupted run is refused. Their forces may differ: the pool's forces are the
// union of the inputs' in order of first appearance (forces within 1e-3 relative are one), each
// pooled over the runs that have it alone (fdt_force_result::pooled_runs), its grouping by run
// or by trajectory decided by their number. The background means (E, pressure, T_kin) are the runs' means
// weighted by their trajectories, errors combined as independent. Writes `output` (the /results
// layout of an fdt output, without frames) and its summary.json.
struct fdt_pool_parameters {
  std::vector<std::string> inputs;
  std::string output = "pooled.h5";
  // > 0: the fit window starts at this lag time for every input (a refit: the window's
  // dependence of T_dyn), instead of the inputs' own (which must then agree).
  double t_min = 0.0;

  void validate() const;
};
fdt_summary pool_fdt(const fdt_pool_parameters& p, io::run_metadata meta);

// Checkpoints, output publication, signals and numerical health as run_shear (shear.hpp). The
// checkpoint holds the unperturbed dynamics, the branch under way (if any), every observable
// and the position: origin, branch (phase), step within the window, completed origins.
fdt_summary run_fdt(const io::loaded_packing& start, const fdt_parameters& p, io::run_metadata meta);
// Continues the run saved in `checkpoint` bit for bit; the parameters that shape the run
// (contact law, rate, dt, transient, origins, window, lags, forces, twin, seed) must equal the
// original's. The analysis options may differ (they act on the finished series only).
fdt_summary resume_fdt(const std::string& checkpoint, const fdt_parameters& p, io::run_metadata meta);

// Another dynamics engine for the same experiment (the LAMMPS backend: `edwards fdt --backend
// lammps`, apps/edwards/cmd_fdt_lammps.cpp). The protocol, the observables, the analysis and the
// outputs are run_fdt's; the engine does the time steps. Where the native run copies its
// dynamics (a branch at a time origin), it forks the engine; at every origin the unperturbed
// trajectory itself continues in a fork too, so that with `twin` the unperturbed window and every
// branch start from identical engine states. Engines are not copied between ranks: under mpirun
// every rank runs every trajectory (the engine decomposes the work itself, as LAMMPS' domains),
// the ranks agree between rounds (stops), and the engine's rank 0 writes the output.
class fdt_engine {
 public:
  virtual ~fdt_engine() = default;
  // Steps may be taken lazily (state() makes the engine current).
  virtual void advance(std::uint64_t steps) = 0;
  [[nodiscard]] virtual const particle_state& state() const = 0;  // forces of the current step included
  [[nodiscard]] virtual const lees_edwards_box& box() const = 0;
  [[nodiscard]] virtual double time() const = 0;
  [[nodiscard]] virtual std::uint64_t step_count() const = 0;
  [[nodiscard]] virtual double dt() const = 0;
  [[nodiscard]] virtual const force_totals& totals() const = 0;               // energy, virial, contacts
  [[nodiscard]] virtual const std::vector<int>& contact_numbers() const = 0;  // per grain, state() order
  // A new engine that continues this one from its current step as a copy would.
  [[nodiscard]] virtual std::unique_ptr<fdt_engine> fork() const = 0;
  // The response force f eps_i along each axis (its own signs) from the current step on, included
  // in this step's forces (as perturbation_force in the native branches).
  virtual void perturb(double f, std::vector<perturbed_axis> axes) = 0;
  [[nodiscard]] virtual int rank() const = 0;   // of this process among the engine's (0: writes)
  [[nodiscard]] virtual int ranks() const = 0;
  // Checkpoints. An engine that saves writes, under `key`, what the factory's `restore` makes a
  // fork of this step from (every rank calls save in the same order; only rank 0's archive is
  // written). run_fdt saves it only where the run continues in a fork of it anyway (between an
  // origin's windows, fdt_trajectory: at_fork_point), so that the restarted run continues from
  // the same fork input as the uninterrupted one. Default: no checkpoints.
  [[nodiscard]] virtual bool saves() const { return false; }
  virtual void save(archive& a, const std::string& key) const {
    (void)a;
    (void)key;
    throw std::logic_error("fdt: this engine writes no checkpoints");
  }
};

struct fdt_engine_factory {
  std::string name;  // "lammps": the metadata's `backend`
  // An engine started from `s` (velocities included; it computes the forces) in `box` with the
  // run's contact law and time step, its clock set to (step, time).
  std::function<std::unique_ptr<fdt_engine>(const particle_state& s, const lees_edwards_box& box,
                                            const contact_parameters& contact, double dt, std::uint64_t step,
                                            double time)>
      start;
  // The engine saved under `key` (fdt_engine::save) back, as a fork of the saved step, on every
  // rank; `base` is the checkpoint's packing (radii, masses, species, ids), the kinematics come
  // from the archive. Empty: the engine writes no checkpoints.
  std::function<std::unique_ptr<fdt_engine>(const particle_state& base, const archive& a, const std::string& key,
                                            const contact_parameters& contact, double dt)>
      restore;
};

// run_fdt with `engine` doing the dynamics: the same start (the profile, the kicks of
// trajectories k >= 1), plan, observables, file, summary.json and numbers as the native run
// within the engines' agreement. Trajectories run one after the other on every rank.
// Checkpoints, if the engine saves: written only at fork points (every trajectory between two
// windows of an origin, or before its first step, or finished), where the engine's trajectory
// continues in a fork of itself; a checkpoint due elsewhere (by steps, seconds, stop_after_steps
// or a signal) is taken at the next such point, each trajectory run on to its own. The rank
// count must stay the same across a restart for the bits to (LAMMPS' decomposition orders its
// sums). An engine that does not save writes none (p.control's cadence then only publishes the
// raw series and runs the full health check), refuses stop_after_steps, and a signal ends the
// run between rounds with the completed origins analysed and written.
fdt_summary run_fdt(const io::loaded_packing& start, const fdt_parameters& p, io::run_metadata meta,
                    const fdt_engine_factory& engine);
// Continues the engine run saved in `checkpoint` (by run_fdt with an engine that saves) bit for
// bit, as resume_fdt does a native run; every rank reads the checkpoint. Refuses a native
// checkpoint, and an engine's in resume_fdt without one.
fdt_summary resume_fdt(const std::string& checkpoint, const fdt_parameters& p, io::run_metadata meta,
                       const fdt_engine_factory& engine);

// The summary in reduced units (R_u = R1) and in the paper's units (R_u = R1 + R2, docs/units.md).
std::string format_summary(const fdt_summary& s);

// summary.json (docs/reference/summary.md): the headline numbers of a finished (or interrupted)
// run, the same numbers as the file's /results. run_fdt writes it beside its output
// (summary_path(p.output)); public for runs that want it elsewhere.
void write_fdt_summary(const std::string& path, const fdt_summary& s, const fdt_parameters& p,
                       const io::run_metadata& meta);

}  // namespace edwards
