#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <fmt/core.h>

#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dynamics.hpp"
#include "edwards/dynamics/langevin_substeps.hpp"
#include "edwards/forces/force_field.hpp"

namespace edwards {

struct langevin_parameters {
  double temperature = 1e-4;  // T (k_B = 1), energy units; >= 0 (0: damped descent)
  double gamma = 1.0;         // friction per unit mass, 1 / time; >= 0 (0: plain velocity Verlet)
  double dt = 0.01;           // time step; > 0
  std::uint64_t seed = 1;     // of the bath noise (and of draw_velocities)

  // Throws std::invalid_argument naming the field, the value and the accepted range.
  void validate() const {
    check("temperature", temperature, std::isfinite(temperature) && temperature >= 0.0, "finite, >= 0");
    check("gamma", gamma, std::isfinite(gamma) && gamma >= 0.0, "finite, >= 0");
    check("dt", dt, std::isfinite(dt) && dt > 0.0, "finite, > 0");
  }
  static void check(std::string_view field, double value, bool ok, std::string_view accepted) {
    if (!ok)
      throw std::invalid_argument(
          fmt::format("langevin_dynamics: {} = {} is out of range; accepted: {}", field, value, accepted));
  }
};

// Equilibrium (underdamped) Langevin dynamics of the grains in any force field: the stationary
// distribution is exp(-U / T) x Maxwell(T) when the field is conservative with potential U
// (frictionless Hertz without contact damping, possibly plus a constant external force such as
// perturbation_force). It is the reference against which the granular measurements are
// calibrated: the same field types (composite_field<pair_force_field<Law>, perturbation_force>,
// as in the sheared run) and the same observables work here.
//
//   m dv = F dt - gamma m v dt + sqrt(2 gamma m T) dW
//
// Integrator: BAOAB (Leimkuhler & Matthews 2013), built from langevin_substeps.hpp: kick(h/2),
// drift(h/2), exact Ornstein-Uhlenbeck step(h), drift(h/2), forces, kick(h/2). Its configurational
// sampling error is O(h^2) with a small constant (exact for harmonic forces), which is why it is
// used for a calibration. Forces are evaluated with the step counter already advanced, as in
// dem_dynamics, so a perturbation switched on at step t_w (and compute_forces() called) acts from
// the first half-kick after t_w.
//
// Noise: counter_rng keyed by (seed, step, grain id, rng_stream::langevin). The noise is a pure
// function of the step and the grain, so a copy of this object (a twin run, e.g. the perturbed
// branch of a response measurement) sees exactly the same noise as the original.
//
// What is not modelled, and why:
//  - The box is fixed: its shear rate is set to 0 (a Lees-Edwards offset already in the box is kept,
//    frozen). Equilibrium has no driving.
//  - Rotations are ignored: angular velocities are left untouched and torques are not integrated.
//    Exact for frictionless fields (no torques). Fields with tangential forces (friction) or with
//    contact damping are not conservative, so no Boltzmann equilibrium exists for them anyway:
//    the dynamics runs, but its stationary state is not at T.
template <force_field Field>
class langevin_dynamics {
 public:
  langevin_dynamics(particle_state s, lees_edwards_box box, Field field, langevin_parameters p = {})
      : state_(std::move(s)), box_(box), field_(std::move(field)), p_(p), rng_(p.seed) {
    p_.validate();
    box_.set_shear_rate(0.0);
    compute_forces();
  }

  // One BAOAB step of length dt.
  void step() {
    const double h = p_.dt;
    langevin::kick(state_, 0.5 * h);
    langevin::drift(state_, 0.5 * h);
    langevin::thermostat(state_, p_.gamma, p_.temperature, h, rng_, step_);
    langevin::drift(state_, 0.5 * h);
    for (Eigen::Index i = 0; i < state_.n(); ++i) box_.wrap(state_.x.col(i), state_.v.col(i), state_.image.col(i));
    ++step_;
    time_ += h;
    compute_forces();
    langevin::kick(state_, 0.5 * h);
  }

  // Redraws every velocity from Maxwell at T (stream rng_stream::velocities, keyed by `key`).
  void draw_velocities(std::uint64_t key = 0) { langevin::maxwell_velocities(state_, p_.temperature, rng_, key); }

  // Recomputes forces for the current positions (after the state or the field was edited).
  void compute_forces() {
    state_.f.setZero();
    state_.torque.setZero();
    totals_ = field_.accumulate(state_, box_, p_.dt, step_);
  }

  // dynamics concept.
  [[nodiscard]] const particle_state& state() const { return state_; }
  particle_state& state() { return state_; }
  [[nodiscard]] const lees_edwards_box& box() const { return box_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  void set_clock(std::uint64_t step, double time) {
    step_ = step;
    time_ = time;
  }

  // parametrized concept: "T", "gamma", "dt" (bad values throw, naming the field). Changing T
  // leaves the velocities as they are: the bath relaxes them at the rate gamma.
  void set_parameter(std::string_view name, double value) {
    langevin_parameters q = p_;
    if (name == "T") q.temperature = value;
    else if (name == "gamma") q.gamma = value;
    else if (name == "dt") q.dt = value;
    else
      throw std::invalid_argument("langevin_dynamics: unknown parameter '" + std::string(name) +
                                  "' (accepted: T, gamma, dt)");
    q.validate();
    p_ = q;
  }
  [[nodiscard]] double parameter(std::string_view name) const {
    if (name == "T") return p_.temperature;
    if (name == "gamma") return p_.gamma;
    if (name == "dt") return p_.dt;
    throw std::invalid_argument("langevin_dynamics: unknown parameter '" + std::string(name) +
                                "' (accepted: T, gamma, dt)");
  }

  [[nodiscard]] const langevin_parameters& parameters() const { return p_; }
  [[nodiscard]] double temperature() const { return p_.temperature; }
  [[nodiscard]] double gamma() const { return p_.gamma; }
  [[nodiscard]] double dt() const { return p_.dt; }
  [[nodiscard]] const Field& field() const { return field_; }
  Field& field() { return field_; }
  // The last force evaluation (at the current positions).
  [[nodiscard]] const force_totals& totals() const { return totals_; }

 private:
  particle_state state_;
  lees_edwards_box box_;
  Field field_;
  langevin_parameters p_;
  counter_rng rng_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  force_totals totals_;
};

static_assert(dynamics<langevin_dynamics<composite_field<>>>);
static_assert(parametrized<langevin_dynamics<composite_field<>>>);

}  // namespace edwards
