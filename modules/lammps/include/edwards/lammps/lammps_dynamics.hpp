#pragma once
// A LAMMPS backend: the toolkit's `dynamics` concept implemented by LAMMPS through its library
// interface. The same packing, contact law (pair_style granular hertz/material + mindlin +
// viscoelastic damping) and Lees-Edwards shear (fix deform yz erate, remap v), with LAMMPS' own
// domain decomposition when the program runs under mpirun (every rank constructs the same
// lammps_dynamics; LAMMPS splits the box over MPI_COMM_WORLD). docs/lammps.md, "The LAMMPS
// backend", says what is gathered when and which conventions differ from dem_dynamics.
//
// Laziness, which is what makes the backend fast: step() only counts; the steps are run in one
// `run N` when something needs the state (state(), totals(), a perturbation change, a parameter
// change). The state is gathered from all ranks only when state() is called for a new step, i.e.
// when an observable samples. Running N steps at once or one by one gives the same bits (the runs
// share fix deform's start step and skip the setup between them).
//
// Collective: on several ranks every call that runs or gathers must happen on every rank in the
// same order (as it does when every rank runs the same program).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/state.hpp"
#include "edwards/core/types.hpp"
#include "edwards/dynamics/dynamics.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

struct lammps_options {
  contact_parameters contact{};  // damping none or viscoelastic (what pair_style granular shares with us)
  double dt = 0.0;               // > 0
  double skin = 0.0;             // neighbour skin; 0: 0.1 x the largest radius, as make_sheared_dynamics
  // Reneighbour (and so remap grains into the cell) every step, as dem_dynamics wraps every step.
  // Costs speed; the cross-check uses it so that LAMMPS' pair order and images match ours.
  bool reneighbor_every_step = false;
  // LAMMPS' log file. "none": log.lammps in the backend's scratch directory, removed with the
  // backend (this LAMMPS build has no exceptions: an error inside LAMMPS ends the process, and
  // its message is then in that file, left behind, and on the screen if `screen`).
  std::string log = "none";
  bool screen = false;           // LAMMPS' screen output

  // Throws std::invalid_argument naming the field, its value and the accepted range.
  void validate() const;
};

// What a fork is made from (lammps_dynamics::fork_data), and what a checkpoint of the backend
// holds: the gathered state at one step (positions in the cube [0, L)^3, velocities, spins,
// images, that step's forces and torques), the box, the clock, that step's totals and contact
// numbers (the observables' view of the step), and the tangential springs. lammps_dynamics::fork()
// is exactly from_fork_data(fork_data()), so a fork made from stored data continues as the fork
// made in memory would, to the bit.
struct lammps_fork_data {
  particle_state state;
  lees_edwards_box box;
  std::uint64_t step = 0;
  double time = 0.0;
  force_totals totals;
  std::vector<int> contact_numbers;  // per grain, state order
  // pair granular's contact-history records per grain (state order), as LAMMPS' history fix
  // packs them for a migrating atom: {n, then per partner its LAMMPS id (grain + 1) and
  // spring_values doubles, the Mindlin displacement first}. Empty when frictionless (mu = 0:
  // the springs never act and nothing is carried).
  int spring_values = 0;
  std::vector<std::vector<double>> springs;
};

namespace lammps_detail {
struct engine;  // the LAMMPS handle and what its callback reads (src/lammps_dynamics.cpp)
}

class lammps_dynamics {
 public:
  // Starts LAMMPS with the packing `s` (velocities and image counters included) in `box`
  // (its shear rate drives fix deform). Grain i is LAMMPS atom i + 1; s.id is kept for output.
  lammps_dynamics(const particle_state& s, const lees_edwards_box& box, const lammps_options& options);
  ~lammps_dynamics();
  lammps_dynamics(lammps_dynamics&&) noexcept;
  lammps_dynamics& operator=(lammps_dynamics&&) noexcept;
  lammps_dynamics(const lammps_dynamics&) = delete;
  lammps_dynamics& operator=(const lammps_dynamics&) = delete;

  // --- the dynamics concept ---
  void step() { advance(1); }
  void advance(std::uint64_t steps);
  // The state after step_count() steps, gathered from LAMMPS (all ranks) on the first call after
  // the clock moved; cheap afterwards. Positions are brought into the cube [0, L)^3 as
  // dem_dynamics keeps them (LAMMPS holds them in its tilted cell and remaps only on
  // reneighbouring steps); forces and torques are LAMMPS' of the last step (perturbation included).
  [[nodiscard]] const particle_state& state() const;
  [[nodiscard]] const lees_edwards_box& box() const { return box_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  [[nodiscard]] double dt() const { return options_.dt; }

  // Energy (Hertz normal, from the gathered positions), the virial (LAMMPS' compute pressure,
  // symmetric) and contacts of the current step, for the energy and pressure observables.
  [[nodiscard]] const force_totals& totals() const;
  // Contacts per grain (overlapping pairs in the gathered positions), indexed like state().
  [[nodiscard]] const std::vector<int>& contact_numbers() const;

  // --- parametrized: shear_rate and dt, between steps (a new fix deform / timestep) ---
  void set_parameter(std::string_view name, double value);
  [[nodiscard]] double parameter(std::string_view name) const;

  // The response perturbation through LAMMPS (fix external, fed per local atom by id): from
  // start_step on, a force amplitude eps_i along `axis` on grain i (state() order), or along
  // several axes at once, each with its own signs (fdt --axes xz). The same contract and checks
  // as perturbation_force::set, which holds them.
  void set_perturbation(double amplitude, int axis, std::vector<double> eps, std::uint64_t start_step);
  void set_perturbation(double amplitude, std::vector<perturbed_axis> axes, std::uint64_t start_step);
  void clear_perturbation();

  // Restart support, as dem_dynamics::set_clock (LAMMPS' timestep follows).
  void set_clock(std::uint64_t step, double time);

  // A new LAMMPS instance that continues this one from the current step, as a copy of
  // dem_dynamics does (the branches of `edwards fdt`): started from the gathered state
  // (positions, velocities, spins, images), the box and the clock, with this step's forces and
  // torques put back into LAMMPS after its setup, so that its first half-kick is the one this
  // instance would take (the setup's own evaluation, at full-step velocities and without the
  // history update, is discarded). Its cell starts one step ahead of the box, which removes fix
  // deform's tilt lag: from then on the force of step n sees the strain of step n, as in
  // dem_dynamics. With friction it gets this instance's tangential springs exactly (every
  // contact's Mindlin displacement, as tangential_springs() lists them), put into its neighbour
  // list after its setup, so a frictional fork continues its parent to round-off (with mu = 0
  // the springs never act and nothing is carried). Two forks of one instance are the same
  // LAMMPS run to the bit. Not carried: the perturbation (set it again). This instance is not
  // changed (nothing is run or written in it). A fork refuses set_parameter: its one-step lead
  // is tied to the rate and time step it started with. Collective under MPI.
  [[nodiscard]] lammps_dynamics fork() const;
  // What fork() is made from (gathered now: runs the pending steps; collective), and a fork made
  // from it, on every rank from the same data. `options` as this backend's (its skin 0 resolves
  // to 0.1 x the largest radius, as the constructor does); the data's box carries the rate.
  // fork() == from_fork_data(fork_data(), options()) bit for bit: it is written as exactly that.
  // A checkpoint of the backend stores fork_data() (apps/edwards/fdt_lammps_engine.hpp), and a
  // restart continues in from_fork_data of it: exact wherever the uninterrupted run continues in
  // a fork of this step (fdt: at an origin, between its windows). Throws std::invalid_argument
  // naming the field when the data does not fit (sizes, dt, the springs of a frictionless law).
  [[nodiscard]] lammps_fork_data fork_data() const;
  [[nodiscard]] static lammps_dynamics from_fork_data(const lammps_fork_data& data, const lammps_options& options);
  [[nodiscard]] const lammps_options& options() const { return options_; }
  [[nodiscard]] bool forked() const { return tilt_lead_ != 0.0 || forked_; }

  // The tangential springs of pair granular's contact history (LAMMPS' fix NEIGH_HISTORY_GRANULAR):
  // one entry per grain i and contact partner j, with j's view of the same contact listed under
  // j (its xi opposite), sorted by (i, j); grains by state() index. xi is the Mindlin
  // displacement (F_t = -K_t a xi - gamma_t v_t, capped). As LAMMPS holds them at the end of the
  // last `run` (it copies the neighbour list's histories there at the end of every run), after
  // the pending steps are run; in a fork that has not run since, what it was given. For tests
  // and diagnostics. Collective under MPI.
  struct tangential_spring {
    std::size_t i = 0, j = 0;
    vec3 xi = vec3::Zero();
  };
  [[nodiscard]] std::vector<tangential_spring> tangential_springs() const;

  // MPI_COMM_WORLD as LAMMPS sees it (0 and 1 without mpirun).
  [[nodiscard]] int rank() const;
  [[nodiscard]] int ranks() const;
  // How many times the state was gathered from LAMMPS, and how many `run` commands were issued
  // (the cost model above, checked by the tests).
  [[nodiscard]] std::uint64_t gather_count() const { return gathers_; }
  [[nodiscard]] std::uint64_t run_count() const;
  // Any LAMMPS input line (an escape hatch for tests and experiments); runs pending steps first.
  void command(const std::string& line);

 private:
  struct fork_tag {};
  lammps_dynamics(const lammps_fork_data& data, const lammps_options& options, fork_tag);
  // LAMMPS from `s` in the cell `cell` (box_ itself, or one step ahead for a fork), up to its setup.
  void start(const particle_state& s, const lees_edwards_box& cell);
  void flush() const;   // runs the pending steps
  void gather() const;  // state_ <- LAMMPS, if stale
  void measure() const; // totals_ and contact numbers, if stale

  lammps_options options_;
  lees_edwards_box box_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  // Mutable: state() is const in the concept, and gathering is what makes it current.
  mutable std::unique_ptr<lammps_detail::engine> engine_;
  mutable particle_state state_;
  mutable std::uint64_t gathered_step_ = ~std::uint64_t{0};
  mutable std::uint64_t measured_step_ = ~std::uint64_t{0};
  mutable force_totals totals_;
  mutable std::vector<int> contact_numbers_;
  mutable std::uint64_t gathers_ = 0;
  // A fork's LAMMPS tilt leads the box by rate dt L; the gathered positions are folded with the
  // box's offset (LAMMPS' tilt minus the lead).
  double tilt_lead_ = 0.0;
  bool forked_ = false;
};

static_assert(dynamics<lammps_dynamics>);
static_assert(parametrized<lammps_dynamics>);

// The LAMMPS input lines that set up the contact law of `c` (pair_style and pair_coeff),
// checked: damping must be none or viscoelastic. Exposed for tests and docs.
[[nodiscard]] std::vector<std::string> lammps_pair_commands(const contact_parameters& c);

}  // namespace edwards
