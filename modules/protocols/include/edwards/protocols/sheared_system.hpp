#pragma once
#include <stdexcept>

#include <fmt/core.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/contact/contact_time.hpp"
#include "edwards/core/parallel.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/observables/observable.hpp"
#include "edwards/observables/pressure_tensor.hpp"

namespace edwards {

// The driven granular system of the paper: contacts plus an optional perturbing force (switched
// off unless an experiment sets it), integrated by velocity Verlet in the sheared cell.
template <contact_law Law>
using sheared_dynamics = dem_dynamics<composite_field<pair_force_field<Law>, perturbation_force>>;

// The neighbour list's skin in a sheared run, in units of the largest radius: the benchmark's
// (bench/, --skin 0.2), so that it times what runs. Which pairs are listed does not change a bit
// of the results (the touching pairs are the same and are summed in the same order), only how
// often the list is rebuilt: at 200 grains and the default time step (t_c / 50) 0.2 took 3 % less
// time than the 0.1 of before (an fdt run of 389,000 steps: 5.30 s against 5.47-5.50 s; 0.3:
// 5.23-5.26 s; edwards_bench at dt 0.1556, mu 0: 78,400 steps/s at 0.2 and 0.3, 76,200 at 0.1,
// 75,300 at 0.4), outputs bit-identical. A checkpoint keeps the skin it was written with.
inline constexpr double sheared_list_skin = 0.2;

// The contact loop runs on thread_count() threads (--threads, EDWARDS_THREADS); the numbers do not
// depend on it (pair_block_count).
template <contact_law Law>
sheared_dynamics<Law> make_sheared_dynamics(const particle_state& s, const lees_edwards_box& box, const Law& law,
                                            double dt) {
  using field_t = composite_field<pair_force_field<Law>, perturbation_force>;
  pair_force_field<Law> contacts(law, sheared_list_skin * s.max_radius());
  contacts.set_threads(thread_count());
  return sheared_dynamics<Law>(s, box, field_t{{std::move(contacts), perturbation_force{}}}, dt);
}

template <contact_law Law>
pair_force_field<Law>& contacts_of(sheared_dynamics<Law>& md) {
  return std::get<0>(md.field().fields);
}
template <contact_law Law>
const pair_force_field<Law>& contacts_of(const sheared_dynamics<Law>& md) {
  return std::get<0>(md.field().fields);
}
template <contact_law Law>
perturbation_force& perturbation_of(sheared_dynamics<Law>& md) {
  return std::get<1>(md.field().fields);
}

// What observables see of the dynamics now.
template <contact_law Law>
observation observe(const sheared_dynamics<Law>& md) {
  observation o{md.state(), md.box(), &md.totals(), md.step_count(), md.time()};
  o.contact_numbers = &contacts_of(md).contact_numbers();
  o.contact_list = &contacts_of(md).list();
  return o;
}

// The time step of a run: given, or t_c / 50 at the packing's own pressure; refused above t_c / 10.
inline double choose_time_step(double requested, const particle_state& s, const lees_edwards_box& box,
                               const contact_parameters& c) {
  double pressure = 0.0;
  with_contact_law(c, [&](auto law) {
    particle_state copy = s;
    pair_force_field<decltype(law)> field(law, sheared_list_skin * s.max_radius());
    copy.f.setZero();
    copy.torque.setZero();
    pressure = measure_pressure_tensor(s, box, field.accumulate(copy, box, 1.0, 0).virial).trace() / 3.0;
    return 0;
  });
  if (!(pressure > 0.0))
    throw std::invalid_argument(fmt::format(
        "the packing has pressure {:.3g}: it is not jammed, so no contact time sets the time step; "
        "prepare it with `edwards pack` (accepted: pressure > 0)", pressure));
  const auto tc = hertz_contact_time(s.species_table, c, pressure);
  const double dt = requested > 0.0 ? requested : default_dt_fraction * tc.contact_time;
  check_time_step(dt, tc, pressure);
  return dt;
}

}  // namespace edwards
