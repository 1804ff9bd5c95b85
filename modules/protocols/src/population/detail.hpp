#pragma once
// Internal to the population experiment's sources: its plan, the run's state between two levels
// (what a checkpoint saves), measurements and results.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "edwards/analysis/population_annealing.hpp"
#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "edwards/io/checkpoint.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/population.hpp"
#include "edwards/protocols/run_output.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"

namespace edwards::population_detail {

using sampler = auxiliary_langevin;
using annealer = population_annealer<sampler>;
using stage_t = stage<sampler>;

// plan.cpp ------------------------------------------------------------------------------------

struct endpoint_plan {
  std::string name, description;
  double t_star = 0.0;
  bool on_curve = false;  // one of the E_blocked(T*) curve's points
  bool from_a = false;    // leaves the trunk at A (else at B)
};

// The endpoints: the curve (curve1..curveK, T_dyn x span^u), then path2 and path3.
std::vector<endpoint_plan> make_endpoints(const population_parameters& p, double t_dyn);
std::vector<std::string> make_starts(const population_parameters& p);

// The trunk of a start (random: melt, melt -> A; both: hold A, A -> B, hold B; with
// curve_from = "melt" hold A alone, A being the melt) and the index
// of its hold-A stage.
struct trunk_plan {
  std::vector<stage_t> stages;
  std::size_t hold_a = 0;
};
trunk_plan make_trunk(const population_parameters& p, const std::string& start);
// A's temperatures (the melt's with curve_from = "melt"), and whether the trunk goes on to B.
struct point_temperatures {
  double t_star = 0.0, t_aux = 0.0;
};
point_temperatures point_a(const population_parameters& p);
bool trunk_reaches_b(const population_parameters& p);
// From A: T*_A -> T*_k at T_aux_A, T_aux_A -> t_aux_end at T*_k; from B: B -> (T*_k, t_aux_end).
// Then a hold there.
std::vector<stage_t> make_branch(const population_parameters& p, const endpoint_plan& e);
// The per-replica quench at T* = T_aux = quench_temperature.
stage_t make_quench(const population_parameters& p);
// Steps of a stage list, and the replica-steps of a whole run (for progress and the ETA).
std::uint64_t steps_of(const std::vector<stage_t>& stages);
std::uint64_t total_replica_steps(const population_parameters& p, const std::vector<endpoint_plan>& endpoints);

auxiliary_field make_field(const population_parameters& p);
// The population annealer's options: replicas, steps per level, seed (threads: the process's).
population_options options_of(const population_parameters& p);
// The initial population of a start: R samplers at the first level's temperatures, with their
// own seeds and Maxwell velocities; random configurations or copies of the sheared state.
std::vector<sampler> make_replicas(const population_parameters& p, const std::string& start,
                                   const io::loaded_packing& packing);
// Random sequential addition in the packing's cell, overlaps up to 40 % of a radius sum.
particle_state random_configuration(const particle_state& grains, const lees_edwards_box& box, std::uint64_t seed);

// log p(x) at a level for the reweighting: -E / T* - E_block / max(T_aux, t_aux_reweight).
using log_density_fn = annealer::log_density_fn;
log_density_fn make_log_density(const population_parameters& p);

// measure.cpp ---------------------------------------------------------------------------------

// The symmetric yz component of the contacts' virial, sum of (r_y f_z + r_z f_y) / 2: over the
// volume the shear stress sigma_yz (measure_rows), negated the force moment tau = -sigma_yz V that
// the exchange's stress field weights (exchange_chain.hpp).
inline double yz_virial(const force_totals& t) { return 0.5 * (t.virial(1, 2) + t.virial(2, 1)); }

// One row per replica (population_column); `before` are the states before a quench (or the same
// states when there is none).
Eigen::MatrixXd measure_rows(const std::vector<sampler>& states, const std::vector<std::uint64_t>& families,
                             const std::vector<sampler>& before, double blocked_tolerance, bool hessian);
// Moments with family-bootstrap errors from the rows.
population_point make_point(std::string name, double t_star, double t_aux, Eigen::MatrixXd samples,
                            const population_parameters& p);
// Quenches copies of the replicas (in parallel) and measures the blocked states.
population_point measure_quenched(const annealer& pop, const std::string& name, const population_parameters& p);
population_point measure_population(const annealer& pop, const std::string& name, const population_parameters& p);
// Up to `count` frames of p.shear_trajectory spread evenly over those past its transient (frame 0,
// where the shear started, and frames within p.shear_after_strain of it left out), in order.
std::vector<int> shear_frame_picks(const population_parameters& p, std::size_t count);
// The inherent structures of the shear: frames of p.shear_trajectory quenched and measured like
// the endpoints (each frame its own family).
population_point measure_shear_inherent(const population_parameters& p);
population_branch_diagnostics diagnose(const std::string& name, const std::vector<population_level>& levels,
                                       std::size_t from_level);

// results.cpp ---------------------------------------------------------------------------------

// The curve, its fluctuation checks and T_Edw of a finished (or partly finished) start.
void analyse_start(population_start_result& r, const std::vector<endpoint_plan>& endpoints, double energy_shear,
                   double t_dyn, const population_parameters& p);
// T_Edw on the flat-measure curve (every curve point reweighted by |det' H|).
void analyse_flat(population_start_result& r, double energy_shear);
// The two starts against each other at every common point; the combined T_Edw.
void compare_starts(population_summary& s);
// Each start's curve point nearest T_dyn against the shear's inherent structures.
void compare_inherent(population_summary& s);

// The run between two levels ---------------------------------------------------------------------

enum class phase : std::uint64_t { trunk = 0, branch = 1, done = 2 };

struct population_run {
  std::vector<std::string> starts;
  std::vector<endpoint_plan> endpoints;
  std::size_t start_index = 0;
  phase at = phase::trunk;
  std::size_t branch = 0;               // under way, in phase::branch
  std::optional<annealer> current;      // the population stepping now
  std::optional<annealer> at_a;         // the start's population at A, source of the branches from A
  std::optional<annealer> at_b;         // the start's population at B, source of the others
  std::vector<population_start_result> results;  // one per start begun
  std::uint64_t replica_steps = 0;
};

// checkpoint.cpp ------------------------------------------------------------------------------

restart_parameters restart_key(const population_parameters& p, double t_dyn);
// The per-level trace (population_start_result::trace) as a rows x 9 matrix.
Eigen::MatrixXd trace_matrix(const std::vector<std::array<double, 9>>& trace);
void save_run(const population_run& run, io::checkpoint& c, const io::loaded_packing& grains);
// Into `run` as planned (starts and endpoints set); grains: species, radii, masses, ids.
void restore_run(population_run& run, const io::checkpoint& c, const population_parameters& p);

// output.cpp ------------------------------------------------------------------------------------

void write_results(io::trajectory_writer& out, const population_summary& s);
// summary.json beside the output (docs/reference/summary.md), written atomically.
void write_summary_json(const std::string& path, const population_summary& s, const io::run_metadata& meta);

// population.cpp ----------------------------------------------------------------------------------

// The end of a run of either sampler: analysis of every start, the comparison of the starts, the
// shear's inherent structures, the output's tables and summary.json.
population_summary finish_run(population_run& run, run_output& out, const population_parameters& p,
                              const io::run_metadata& meta, population_summary sum, bool done, double seconds);

// exchange.cpp --------------------------------------------------------------------------------

// The replica-exchange sampler over blocked states (exchange_sweeps > 0), fresh or from a checkpoint.
population_summary run_exchange(const io::loaded_packing& start, population_summary sum, const population_parameters& p,
                                const io::run_metadata& meta);
population_summary resume_exchange(const io::checkpoint& c, const std::string& checkpoint, population_summary sum,
                                   const population_parameters& p, const io::run_metadata& meta);

}  // namespace edwards::population_detail
