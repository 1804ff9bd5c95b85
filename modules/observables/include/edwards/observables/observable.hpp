#pragma once
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/core/series.hpp"
#include "edwards/core/state.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/geometry/neighbor_list.hpp"

namespace edwards {

// What an observable is shown at each sample: the state, the box, the totals of the last force
// evaluation (energy, virial, contacts) when the dynamics has them, and the clock.
struct observation {
  const particle_state& state;
  const lees_edwards_box& box;
  const force_totals* forces = nullptr;  // null when the dynamics computes none
  std::uint64_t step = 0;
  double time = 0.0;
  // Contacts per grain of the last force evaluation (pair_force_field::contact_numbers()),
  // null when not at hand; observables that need them then derive them from the positions.
  const std::vector<int>* contact_numbers = nullptr;
  // The force field's neighbour list when it lists every pair that can touch at these positions
  // (pair_force_field::list() right after an evaluation), null otherwise: observables that need
  // the contact network then filter it instead of building a list of their own.
  const neighbor_list* contact_list = nullptr;
};

// An observable reads a state and never changes it. It knows nothing of the dynamics that made
// the state: the same one serves the sheared run, the auxiliary-model sampler or an external engine.
template <class O>
concept observable = requires(O& o, const O& co, const observation& obs) {
  o.sample(obs);                                          // record one sample
  o.reset();                                              // forget all samples
  { co.name() } -> std::convertible_to<std::string>;
  { co.result() } -> std::convertible_to<std::vector<series>>;  // what it measured, HDF5-writable
};

// An observable that compares each sample with reference states taken at chosen time origins
// t_w (MSD, response): the fluctuation-dissipation analyzer takes the origins as realisations.
template <class O>
concept multi_origin_observable = observable<O> && requires(O& o, const O& co, const observation& obs) {
  o.add_origin(obs);                                          // take the current state as an origin
  { co.origin_count() } -> std::convertible_to<std::size_t>;
};

}  // namespace edwards
