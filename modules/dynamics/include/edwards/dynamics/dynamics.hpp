#pragma once
#include <concepts>
#include <cstdint>
#include <string_view>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// Anything that advances a particle state: the driven granular integrator, the auxiliary-model
// Langevin sampler, or an adapter around an external engine. Observables, the annealing
// scheduler and the fluctuation-dissipation protocol see only this.
template <class D>
concept dynamics = requires(D& d, const D& cd) {
  d.step();
  { cd.state() } -> std::convertible_to<const particle_state&>;
  { cd.box() } -> std::convertible_to<const lees_edwards_box&>;
  { cd.time() } -> std::convertible_to<double>;
  { cd.step_count() } -> std::convertible_to<std::uint64_t>;
};

// Dynamics whose parameters (shear rate, temperatures, time step) can be changed by name between
// steps; the annealing scheduler drives these. Unknown names throw std::invalid_argument.
template <class D>
concept parametrized = requires(D& d, std::string_view name, double value) {
  d.set_parameter(name, value);
  { d.parameter(name) } -> std::convertible_to<double>;
};

}  // namespace edwards
