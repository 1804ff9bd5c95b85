#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

#include "edwards/core/parallel.hpp"
#include "edwards/dynamics/dynamics.hpp"
#include "edwards/forces/force_field.hpp"

namespace edwards {

// Driven dissipative granular dynamics: velocity Verlet for translation and rotation in the
// sheared cell. Forces are evaluated at the half-kicked velocities (as LAMMPS' nve/sphere), and
// the box is advanced together with the positions so the offset matches the new positions.
template <force_field Field>
class dem_dynamics {
 public:
  dem_dynamics(particle_state s, lees_edwards_box b, Field field, double dt)
      : state_(std::move(s)), box_(b), field_(std::move(field)), dt_(dt) {
    if (!(dt_ > 0.0)) throw std::invalid_argument("dem_dynamics: time step dt must be > 0");
    compute_forces();
  }

  void step() {
    const double h = 0.5 * dt_;
    // The cell moves first (the kick and drift do not read it), so each grain is kicked, drifted
    // and wrapped in one pass.
    box_.advance(dt_);
    for_grains([&](Eigen::Index begin, Eigen::Index end) {
      kick(h, begin, end);
      for (Eigen::Index i = begin; i < end; ++i) {
        state_.x.col(i) += dt_ * state_.v.col(i);
        box_.wrap(state_.x.col(i), state_.v.col(i), state_.image.col(i));
      }
    });
    ++step_;
    time_ += dt_;
    compute_forces();
    for_grains([&](Eigen::Index begin, Eigen::Index end) { kick(h, begin, end); });
  }

  // Sets every grain on the linear shear profile v_y = shear_rate (z - L/2) (plus nothing else).
  void impose_streaming_profile() {
    for (Eigen::Index i = 0; i < state_.n(); ++i) state_.v(1, i) = box_.streaming_velocity(state_.x(2, i));
  }

  [[nodiscard]] const particle_state& state() const { return state_; }
  particle_state& state() { return state_; }
  [[nodiscard]] const lees_edwards_box& box() const { return box_; }
  lees_edwards_box& box() { return box_; }
  [[nodiscard]] const Field& field() const { return field_; }
  Field& field() { return field_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const force_totals& totals() const { return totals_; }

  // Restart support: the step counter and the time.
  void set_clock(std::uint64_t step, double time) {
    step_ = step;
    time_ = time;
  }
  // Restart support: the totals of the saved step's evaluation, restored with its forces (in
  // state()) rather than recomputed, which would advance the contact histories a second time.
  void restore_totals(const force_totals& t) { totals_ = t; }

  void set_parameter(std::string_view name, double value) {
    if (name == "shear_rate") box_.set_shear_rate(value);
    else if (name == "dt") {
      if (!(value > 0.0)) throw std::invalid_argument("dem_dynamics: dt must be > 0");
      dt_ = value;
    } else
      throw std::invalid_argument("dem_dynamics: unknown parameter '" + std::string(name) +
                                  "' (accepted: shear_rate, dt)");
  }
  [[nodiscard]] double parameter(std::string_view name) const {
    if (name == "shear_rate") return box_.shear_rate();
    if (name == "dt") return dt_;
    throw std::invalid_argument("dem_dynamics: unknown parameter '" + std::string(name) + "'");
  }

  // Recomputes forces for the current positions (after the state was edited from outside).
  void compute_forces() {
    state_.f.setZero();
    state_.torque.setZero();
    totals_ = field_.accumulate(state_, box_, dt_, step_);
  }

 private:
  void kick(double h, Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index i = begin; i < end; ++i) {
      state_.v.col(i) += (h / state_.mass[i]) * state_.f.col(i);
      state_.w.col(i) += (h / state_.inertia[i]) * state_.torque.col(i);
    }
  }

  // body(begin, end) over contiguous ranges of grains: on the field's threads from 4,096 grains
  // (where the contact loop threads too), else in one call. Every grain's arithmetic is its own,
  // so the bits do not depend on the split.
  template <class Body>
  void for_grains(Body&& body) {
    const Eigen::Index n = state_.n();
    unsigned threads = 1;
    if constexpr (requires(const Field& f) { f.threads(); }) threads = field_.threads();
    if (threads <= 1 || n < 4096) {
      body(Eigen::Index{0}, n);
      return;
    }
    const auto t = static_cast<Eigen::Index>(threads);
    parallel_for(threads, threads, [&](std::size_t c) {
      const auto k = static_cast<Eigen::Index>(c);
      body(k * n / t, (k + 1) * n / t);
    });
  }

  particle_state state_;
  lees_edwards_box box_;
  Field field_;
  double dt_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  force_totals totals_;
};

}  // namespace edwards
