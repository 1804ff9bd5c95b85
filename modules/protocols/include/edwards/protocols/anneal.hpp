#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "edwards/analysis/statistics.hpp"
#include "edwards/ensembles/blocked_state.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/run_control.hpp"

namespace edwards {

// The Edwards-temperature experiment (paper Fig. 3, PHYSICS.md section 6).
//
// Protocol. The auxiliary model exp(-E/T* - E_block/T_aux) is sampled by auxiliary_langevin in
// the sheared packing's cell, frozen (same volume, same Lees-Edwards offset, no shear):
//   trunk:   equilibrate at A = (T*_A, T_aux_A), then anneal both geometrically to B;
//   paths:   each from its own copy of B (annealing_scheduler, one after the other), lowers T_aux
//            geometrically to t_aux_final while T* goes geometrically to the path's endpoint:
//            path1 T_dyn, path2 T_dyn / path2_factor, path3 T* held at T*_B, and (scan) further
//            endpoints log-spaced around T_dyn;
//   route2:  (second_route) from the state equilibrated at A straight to (T_dyn, t_aux_final) in
//            one geometric stage of the same total length, with independent noise, not passing B;
//            with it path1_replica, route 1 (A -> B -> T_dyn) again from A with independent noise:
//            the spread of one route, against which the two routes are compared;
//   quench:  every path ends with quench_steps at T* = T_aux = quench_temperature (weights w_E =
//            w_B = 1): damped descent of E + E_block to the nearest blocked state. From a state
//            already near-blocked this moves E only by ~ E_block / stiffness; it resolves the
//            rare ends in a local minimum of E_block alone (F along a soft mode, see
//            auxiliary_langevin.hpp). E before and after is recorded. The report's final state is
//            the quench's end taken by FIRE (fire_minimizer.hpp, at most minimize_steps) to the
//            nearest minimum of E: the quench alone leaves most ends short of force balance.
// The branches from B share the noise stream (keys (seed, step, grain)): common random numbers,
// so endpoint differences are not differences of noise. route2 uses seed + 1.
//
// Scaled down. The paper ran 4e7 iterations per stage; the defaults below (2.4e5 steps per stage,
// 5e4 per quench, 3.0e6 steps in all with the scan and route 2) take about 2-3 minutes of one core
// for 200 grains (~2e4 steps/s). They are 170 times shorter than the paper's: longer runs
// (--scale, --*-steps) are the check that the results do not depend on the annealing rate.
struct anneal_parameters {
  double t_star_a = 3.4e-2, t_aux_a = 3e-8;    // A
  double t_star_b = 3.4e-4, t_aux_b = 3e-10;   // B
  double t_aux_final = 1e-14;                  // end of every path's T_aux ramp
  double quench_temperature = 1e-14;           // T* = T_aux during the final quench
  double t_dyn = 0.0;                          // path-1 endpoint; 0: from the shear reference
  double path2_factor = 8.2;                   // path-2 endpoint T_dyn / factor (paper 2.8e-5 / 3.4e-6)
  // How a path from B reaches its endpoint: "together" (the paper: T* and T_aux geometric in one
  // stage) or "t_star_first" (T* to the endpoint at T_aux_B held, then T_aux -> t_aux_final at the
  // endpoint T*; t_star_fraction of path_steps for the first stage). The second lets the E bias act
  // while T_aux still allows rearrangements; both end at the same (T*, T_aux -> 0).
  std::string path_order = "together";
  double t_star_fraction = 0.5;

  std::uint64_t equilibrate_steps = 240'000;   // at A
  std::uint64_t anneal_steps = 240'000;        // A -> B
  std::uint64_t path_steps = 240'000;          // B -> endpoint
  std::uint64_t quench_steps = 50'000;
  std::uint64_t minimize_steps = 50'000;       // FIRE after the quench; 0: off
  std::uint64_t record_every = 0;              // steps between samples; 0: about 200 per stage

  double dt = 0.2;                             // sampler step (clamped by the curvature bound)
  double gamma = 0.02;                         // friction per unit mass (low: fast soft modes)
  double quench_gamma = 0.0;                   // friction during the quench; 0: gamma
  double dt_safety = 1.0;
  std::uint64_t seed = 1;
  double shear_modulus = 1.0, poisson_ratio = 0.2;  // Hertz law of the auxiliary field

  double blocked_tolerance = 1e-3;             // blocked: max |F_a| / <f> <= this

  bool scan = true;                            // extra T* endpoints for T_Edw
  std::size_t scan_points = 5;                 // T_dyn * scan_factor^u, u in linspace(-1, 1)
  double scan_factor = 10.0;
  bool second_route = true;

  std::size_t reference_batches = 10;          // batch means for the error of <E> during shear
  double reference_skip = 0.0;                 // fraction of the shear series dropped (transient)

  std::string output = "anneal.h5";
  std::string checkpoint;            // "": default_checkpoint_path(output), i.e. anneal.ckpt.h5
  run_control::options control{};    // progress, checkpoint cadence (steps counted over all paths)
  health_limits health{};            // finite state, overlaps (no kinetic bound: the bath sets it)

  // Throws std::invalid_argument naming the field, the value and the accepted range.
  void validate() const;
};

// The shear run's numbers the experiment compares with.
struct shear_reference {
  std::string source;                          // file, or "" when built in memory
  std::vector<double> energy;                  // E along the unperturbed sheared trajectory
  estimate energy_mean;                        // error: batch means
  double energy_sd = 0.0;
  std::size_t batches = 0;
  double autocorrelation_samples = 0.0;        // integrated autocorrelation time, in samples
  std::vector<std::pair<std::string, estimate>> t_dyn_species;  // empty when the file has none
  estimate t_dyn;                              // weighted over species; 0 when absent

  [[nodiscard]] double z_score(double e) const;     // (e - <E>) / sd
  [[nodiscard]] double percentile(double e) const;  // % of shear samples below e
};

// The T_dyn the T* endpoints of an Edwards experiment are built around: `option` when > 0, else
// the reference's. Throws std::invalid_argument (naming `protocol`) when neither is usable.
estimate endpoint_t_dyn(double option, const shear_reference& reference, const std::string& protocol);

// From energy samples (and optional per-species T_dyn): mean, sd, batch-means error, tau_int.
// T_dyn combines the species with weights 1/error^2; its error is the same weighted mean of the
// species' errors (exact for fully correlated errors: both species come from the same origins).
// Species without a positive error are left out; a combined value <= 0 leaves T_dyn = 0 (absent).
shear_reference make_shear_reference(std::vector<double> energy,
                                     std::vector<std::pair<std::string, estimate>> t_dyn_species = {},
                                     std::size_t batches = 10);
// From an `fdt` (or `shear`) file: series "energy" column "E" after the first `skip` fraction;
// attributes /results/f<force_index>/<species> T_dyn, T_dyn_error when present.
shear_reference read_shear_reference(const std::string& path, std::size_t batches = 10, double skip = 0.0,
                                     int force_index = 0);

// One annealed path, after its quench.
struct anneal_path_result {
  std::string name;         // path1, path2, path3, scan<k>, route2, path1_replica
  std::string description;
  double t_star_end = 0.0;  // the path's T* endpoint (before the quench)
  double energy_before_quench = 0.0;
  blocked_state_report report;
  double z_score = 0.0, percentile = 0.0;
  int frame = -1;           // frame of the final state in the output file
  bool from_branch_point = true;  // false for route2 and path1_replica (not branches of the shared B)
  bool replica = false;           // path1_replica
};

// T_Edw: the T* endpoint at which the final E equals <E> during shear, by a local straight-line
// fit of E against log10 T* over the endpoints from B nearest to the crossing.
struct edwards_temperature {
  bool found = false;
  std::string note;           // why not found, or "extrapolated"
  estimate t_edw;
  estimate ratio;             // T_Edw / T_dyn
  line_fit fit;               // E = intercept + slope log10 T*
  std::vector<std::string> used;  // endpoints in the fit
  double error_from_mean = 0.0, error_from_fit = 0.0;  // in log10 T_Edw
};

struct anneal_summary {
  anneal_parameters parameters;
  shear_reference reference;
  estimate t_dyn;                      // used for the endpoints
  std::size_t grains = 0;
  // Equilibration at A: <E> over the first and second half of the stage and <E_block> over
  // (3N/2) T_aux (1 for a harmonic E_block in equilibrium).
  estimate energy_a_first_half, energy_a_second_half;
  double e_block_equipartition_a = 0.0;
  blocked_state_report at_a, at_b;
  std::vector<anneal_path_result> paths;
  edwards_temperature t_edw;
  // The same fit on E at the end of each path's T_aux ramp, before the quench: a diagnostic only,
  // those configurations are not blocked when the ramp ends in a minimum of E_block with F != 0.
  edwards_temperature t_edw_before_quench;
  bool has_route2 = false;
  comparison path_independence;        // route2 vs path1 final E; error from the spread below
  double endpoint_scatter = 0.0;       // residual sd of final E about a line in log T* (from B)
  double replica_spread = 0.0;         // |E(path1) - E(path1_replica)| / sqrt(2): one run's sd from A
  std::uint64_t steps_total = 0, clamped_steps = 0;
  double seconds = 0.0;
  bool interrupted = false;
};

// Checkpoints, output publication, signals and numerical health as run_shear (shear.hpp): a
// checkpoint at the start, every control.checkpoint_steps steps and / or checkpoint_seconds of
// wall time (steps counted over the trunk and every path), on SIGINT / SIGTERM or stop_after_steps
// (then summary.interrupted, with the results of the paths finished so far), and at the end. It
// holds the phase (equilibration, A -> B, the path under way by name), the scheduler's position
// in it, the samplers (the current one, the trunk, which is B once reached, A, and the final
// state of every finished path), every recorder's series, the output's frames and the parameters
// that shape the run. The output file is <output>.part while running, published over <output> at
// every checkpoint.
anneal_summary run_anneal(const io::loaded_packing& start, const shear_reference& reference,
                          const anneal_parameters& p, io::run_metadata meta);
// Continues the run saved in `checkpoint` bit for bit: same samplers, series, frames and results
// as the uninterrupted run. The parameters that shape the run (temperatures, stage lengths,
// sampling, path order, scan, second route, dt, gamma, seed, Hertz law, blocked tolerance and the
// T_dyn used for the endpoints) must equal the original's (std::invalid_argument naming the
// first that differs, its option and both values); the reference's <E> and its error may differ
// (they act on the results only).
anneal_summary resume_anneal(const std::string& checkpoint, const shear_reference& reference,
                             const anneal_parameters& p, io::run_metadata meta);

// T_Edw from (T* endpoint, final E) pairs; `names` label them. Pure, for tests.
edwards_temperature find_edwards_temperature(const std::vector<double>& t_star, const std::vector<double>& energy,
                                             const std::vector<std::string>& names, estimate energy_mean,
                                             estimate t_dyn);

std::string format_summary(const anneal_summary& s);

}  // namespace edwards
