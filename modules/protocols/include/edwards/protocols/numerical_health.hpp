#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "edwards/core/state.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// A run whose numbers went wrong: the message says what, at which step and which grain.
class numerical_failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct health_limits {
  std::uint64_t every = 1000;         // steps between full checks (0: only at checkpoints)
  double kinetic_factor = 1e3;        // peculiar + rotational kinetic energy <= factor * energy scale
  // Overlap <= this * the smaller radius of the pair. A blow-up, not a stiff packing: frictional
  // shear of the 10 MPa packing at fixed volume dilates its stress ~15-fold and reaches 0.2.
  double max_overlap_fraction = 0.5;
  void validate() const;              // std::invalid_argument naming the field
};

// Stops a run with numerical_failure, cheaply: after every step the force totals are checked
// (O(1): a non-finite position, velocity or force on any grain in contact makes the virial
// non-finite); every `every` steps and before every checkpoint, every grain (positions,
// velocities, angular velocities, forces and torques finite; kinetic energy bounded) and every
// contact (overlap bounded). So no checkpoint is written of a broken state: the last one stays
// good, and the message names it.
class health_monitor {
 public:
  // energy_scale: the elastic energy of the starting state (<= 0 turns the kinetic bound off).
  health_monitor(health_limits limits, double energy_scale, std::string label);

  void after_step(const particle_state& s, const lees_edwards_box& box, const force_totals& t, std::uint64_t step) const {
    const bool totals_ok = std::isfinite(t.energy) && t.virial.allFinite();
    if (!totals_ok || (limits_.every > 0 && step % limits_.every == 0)) full_check(s, box, t, step);
  }
  void full_check(const particle_state& s, const lees_edwards_box& box, const force_totals& t, std::uint64_t step) const;
  void set_last_checkpoint(const std::string& path, std::uint64_t step);
  [[nodiscard]] const health_limits& limits() const { return limits_; }

 private:
  [[noreturn]] void fail(std::uint64_t step, const lees_edwards_box& box, const std::string& what) const;
  health_limits limits_;
  double energy_scale_;
  std::string label_;
  std::string checkpoint_;
  std::uint64_t checkpoint_step_ = 0;
};

}  // namespace edwards
