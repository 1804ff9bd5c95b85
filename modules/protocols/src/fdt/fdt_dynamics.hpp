#pragma once
// Internals of run_fdt (not installed): the few things the experiment does to its dynamics beyond
// the `dynamics` concept, for the two kinds it runs. The native sheared_dynamics<Law> is copied
// at an origin and checkpointed at any step; an fdt_engine (fdt.hpp: the LAMMPS backend) is forked,
// and checkpointed (if it saves) only where the run continues in a fork of it.
// fdt_trajectory is written once against these functions.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "edwards/dynamics/dynamics.hpp"
#include "edwards/observables/observable.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/sheared_system.hpp"

namespace edwards::fdt_detail {

// An fdt_engine as a value that models `dynamics` (move-only: an engine is forked, not copied).
class engine_dynamics {
 public:
  explicit engine_dynamics(std::unique_ptr<fdt_engine> e) : e_(std::move(e)) {
    if (!e_) throw std::logic_error("fdt: an engine factory returned no engine");
  }
  void step() { e_->advance(1); }
  [[nodiscard]] const particle_state& state() const { return e_->state(); }
  [[nodiscard]] const lees_edwards_box& box() const { return e_->box(); }
  [[nodiscard]] double time() const { return e_->time(); }
  [[nodiscard]] std::uint64_t step_count() const { return e_->step_count(); }
  [[nodiscard]] double dt() const { return e_->dt(); }
  [[nodiscard]] const force_totals& totals() const { return e_->totals(); }
  [[nodiscard]] const fdt_engine& engine() const { return *e_; }
  [[nodiscard]] fdt_engine& engine() { return *e_; }

 private:
  std::unique_ptr<fdt_engine> e_;
};
static_assert(dynamics<engine_dynamics>);

// Whether a trajectory on this dynamics is native: saved at any step and travels between ranks.
// An engine's is saved only at fork points (fdt_trajectory::at_fork_point), if the engine saves.
template <class D>
inline constexpr bool checkpointable = !std::is_same_v<D, engine_dynamics>;

inline observation observe(const engine_dynamics& d) {
  observation o{d.state(), d.box(), &d.totals(), d.step_count(), d.time()};
  o.contact_numbers = &d.engine().contact_numbers();
  return o;
}

// A branch at a time origin: an exact copy of the native dynamics; a fork of an engine.
template <contact_law Law>
sheared_dynamics<Law> branch_of(const sheared_dynamics<Law>& md) {
  return md;
}
inline engine_dynamics branch_of(const engine_dynamics& d) { return engine_dynamics(d.engine().fork()); }

// At an origin, before it is taken: the engine's unperturbed trajectory continues in a fork, so
// that the twin window and the branches (forks of that fork) start from identical engines. A
// native copy is exact already.
template <contact_law Law>
void renew_at_origin(sheared_dynamics<Law>&) {}
inline void renew_at_origin(engine_dynamics& d) { d = branch_of(d); }

// The force f eps_i along each axis (its own signs) from the current step on. Natively it is
// added to the forces of step t_w, which the first half kick uses, and is in every later
// evaluation; no re-evaluation of step t_w, so the branch shares the unperturbed run's forces
// there, springs and damping included. The engine does the same on its side.
template <contact_law Law>
void perturb(sheared_dynamics<Law>& b, double f, std::vector<perturbed_axis> axes) {
  auto& pf = perturbation_of(b);
  pf.set(f, std::move(axes), b.step_count());
  pf.accumulate(b.state(), b.box(), b.dt(), b.step_count());
}
inline void perturb(engine_dynamics& b, double f, std::vector<perturbed_axis> axes) {
  b.engine().perturb(f, std::move(axes));
}

// The health check after a step: natively the O(1) totals check every step and a full check
// every health.every steps; an engine only the full check (each look at its state makes it run
// the steps it deferred and gather them).
template <contact_law Law>
void check_after_step(const health_monitor& h, const sheared_dynamics<Law>& md) {
  h.after_step(md.state(), md.box(), md.totals(), md.step_count());
}
inline void check_after_step(const health_monitor& h, const engine_dynamics& d) {
  if (h.limits().every > 0 && d.step_count() % h.limits().every == 0)
    h.full_check(d.state(), d.box(), d.totals(), d.step_count());
}

// The contact loop's threads (native only: an engine has its own parallelism).
template <contact_law Law>
void share_threads(sheared_dynamics<Law>& md, unsigned threads) {
  contacts_of(md).set_threads(threads);
}
inline void share_threads(engine_dynamics&, unsigned) {}

}  // namespace edwards::fdt_detail
