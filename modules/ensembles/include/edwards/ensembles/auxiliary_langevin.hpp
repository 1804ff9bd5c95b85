#pragma once
#include <cstdint>
#include <string_view>

#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dynamics.hpp"
#include "edwards/ensembles/auxiliary_field.hpp"

namespace edwards {

// Langevin sampler of the auxiliary model at fixed volume (PHYSICS.md section 6):
//
//     P(x) ~ exp(-E / T* - E_block / T_aux)
//
// Formulation. Any temperature theta with the potential U = (theta/T*) E + (theta/T_aux) E_block
// samples exactly this P(x). The sampler takes
//
//     theta = min(T*, T_aux),   U = w_E E + w_B E_block,   w_E = theta/T* <= 1,  w_B = theta/T_aux <= 1
//
// i.e. the potential T_aux/T* E + E_block at temperature T_aux in the paper's regime T_aux << T*
// (and E + T*/T_aux E_block at T* in the opposite one). Why it is stable: both weights are at most
// 1, so the curvature of U never exceeds that of E + E_block, which depends on the packing only;
// the stable time step therefore stays bounded away from 0 as T_aux -> 0. The textbook choice
// E + (T*/T_aux) E_block at T* has curvature ~ (T*/T_aux) |K|^2 and would need dt ~ sqrt(T_aux/T*).
// The two are the same Langevin process seen with clocks differing by sqrt(T*/T_aux) (and gamma
// rescaled accordingly), so nothing is lost: this one just keeps the step bounded. As T_aux -> 0
// the noise vanishes and the dynamics becomes damped descent of E_block: the configuration blocks.
//
// Velocities are sampled at theta: m <v_x^2> = theta = sampling_temperature(). When T* or T_aux
// changes theta, velocities are scaled by sqrt(theta_new / theta_old), which maps the Maxwell
// distribution at theta_old exactly onto that at theta_new, so an anneal does not heat the bath.
// Forces are kept as F = -grad E and -grad E_block separately, so a change of weights costs O(N)
// and no re-evaluation.
//
// Integrator: BAOAB (Leimkuhler & Matthews 2013), friction gamma per unit mass, translation only
// (frictionless: no torques; angular velocities are left untouched). Noise from counter_rng keyed
// by (seed, step, grain id, rng_stream::langevin).
//
// Time-step rule: each step uses h = min(dt, dt_safety / sqrt(Omega^2)), with
// Omega^2 = auxiliary_field::curvature_bound(w_E, w_B) from the current positions, a rigorous
// upper bound on omega_max^2 of E and of the Gauss-Newton part of E_block (Gershgorin, typically
// 2-10 times too large). Verlet is stable for h omega < 2; the default dt_safety = 1 keeps
// h omega_max <= 1 with margin for the omitted part. For unbiased sampling choose dt below the
// bound (last_dt() == dt, clamped_steps() == 0): a state-dependent step is only a safety net.
// dt_safety = 0 disables the clamp.
//
// The box is taken as given (the sheared packing's cell, Lees-Edwards offset included) and frozen:
// its shear rate is set to 0.
//
// Restart: there is no hidden state. A sampler built from (state(), box(), parameters()) with
// set_clock(step_count(), time()) continues bit for bit (the contact sums run in (i, j) order
// whatever the neighbour list's build history). Velocities are in the state; the clamp count
// (a diagnostic) is set back with restore_step_control().
//
// Annealing, for users: as T_aux -> 0 with T* >> T_aux the weight w_E = T_aux/T* of E vanishes and
// the dynamics is damped descent of E_block alone, which has local minima with F != 0 (F along a
// zero mode of the Hessian K of E, so grad E_block = -2 K F = 0). In tests about one anneal in five
// of a 16-grain packing with T* held ended in one; lowering T* along (w_E -> 1) removed them all.
// Check report_blocked_state() (blocked_state.hpp) at the end of every path. Low friction
// (gamma ~ 0.02-0.1 in reduced units) relaxes the soft modes of E_block much faster than gamma ~ 1
// (overdamped rate 2 lambda^2 / (gamma m) for a mode of K with eigenvalue lambda).
struct auxiliary_langevin_parameters {
  double t_star = 1e-4;   // T*, energy units; > 0
  double t_aux = 1e-8;    // T_aux, force^2 units; > 0
  double dt = 0.05;       // requested step, sampler clock; > 0
  double gamma = 1.0;     // friction per unit mass; >= 0
  double dt_safety = 1.0; // h <= dt_safety / sqrt(curvature bound); >= 0, 0 = no clamp
  std::uint64_t seed = 1;

  // Throws std::invalid_argument naming the field, the value and the accepted range.
  void validate() const;
};

class auxiliary_langevin {
 public:
  auxiliary_langevin(particle_state s, lees_edwards_box box, auxiliary_field field = auxiliary_field(),
                     auxiliary_langevin_parameters p = {});

  // One BAOAB step.
  void step();
  // Redraws all velocities from Maxwell at theta (stream rng_stream::velocities, keyed by `key`).
  void draw_velocities(std::uint64_t key = 0);
  // A new noise seed from the next step on: copies of one sampler (the replicas of a population
  // after resampling) then follow independent noise. Nothing else changes.
  void reseed(std::uint64_t seed) {
    p_.seed = seed;
    rng_ = counter_rng(seed);
  }
  // Recomputes forces for the current positions (after the state was edited from outside).
  void compute_forces();

  // dynamics concept.
  [[nodiscard]] const particle_state& state() const { return state_; }
  particle_state& state() { return state_; }
  [[nodiscard]] const lees_edwards_box& box() const { return box_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  void set_clock(std::uint64_t step, double time) { step_ = step, time_ = time; }

  // parametrized concept: "T_star", "T_aux", "dt", "gamma", "dt_safety". Unknown names and bad
  // values throw std::invalid_argument. Read-only: "theta" (sampling temperature), "w_E", "w_B".
  void set_parameter(std::string_view name, double value);
  [[nodiscard]] double parameter(std::string_view name) const;
  [[nodiscard]] const auxiliary_langevin_parameters& parameters() const { return p_; }

  [[nodiscard]] double sampling_temperature() const { return theta_; }
  [[nodiscard]] double energy_weight() const { return field_.energy_weight(); }
  [[nodiscard]] double block_weight() const { return field_.block_weight(); }

  // Step control: the step the next step() will use, the one the last used, and how many steps
  // were shortened by the curvature bound.
  [[nodiscard]] double next_dt() const;
  [[nodiscard]] double last_dt() const { return last_dt_; }
  [[nodiscard]] std::uint64_t clamped_steps() const { return clamped_; }
  // For a restart: the step control's counters as they were (they do not affect the dynamics).
  void restore_step_control(std::uint64_t clamped_steps, double last_dt) { clamped_ = clamped_steps, last_dt_ = last_dt; }

  // The last force evaluation (at the current positions).
  [[nodiscard]] const auxiliary_field& field() const { return field_; }
  auxiliary_field& field() { return field_; }
  [[nodiscard]] const force_totals& totals() const { return field_.totals(); }
  [[nodiscard]] const std::vector<int>& contact_numbers() const { return field_.contact_numbers(); }
  [[nodiscard]] double energy() const { return field_.energy(); }
  [[nodiscard]] double e_block() const { return field_.e_block(); }
  // sum m |v|^2 / (3 N): equals theta on average at equilibrium.
  [[nodiscard]] double kinetic_temperature() const;

 private:
  void update_weights();
  void combine_forces();

  particle_state state_;
  lees_edwards_box box_;
  auxiliary_field field_;
  auxiliary_langevin_parameters p_;
  counter_rng rng_;
  double theta_ = 0.0;
  double time_ = 0.0;
  double last_dt_ = 0.0;
  std::uint64_t step_ = 0;
  std::uint64_t clamped_ = 0;
};

static_assert(dynamics<auxiliary_langevin>);
static_assert(parametrized<auxiliary_langevin>);

}  // namespace edwards
