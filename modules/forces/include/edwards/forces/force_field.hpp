#pragma once
#include <concepts>
#include <cstddef>

#include <Eigen/Core>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// What a force evaluation reports besides the forces themselves.
struct force_totals {
  double energy = 0.0;                              // elastic (potential) energy
  Eigen::Matrix3d virial = Eigen::Matrix3d::Zero(); // sum over pairs of r_ij (x) F_ij
  std::size_t contacts = 0;

  force_totals& operator+=(const force_totals& o) {
    energy += o.energy;
    virial += o.virial;
    contacts += o.contacts;
    return *this;
  }
};

// A force field *adds* its forces and torques to the state (the integrator zeroes them first),
// so fields compose by summation: contacts + an external perturbation + a bias, for example.
// `step` lets time-dependent terms (a perturbation switched on at t_w) know the time.
template <class F>
concept force_field = requires(F& field, particle_state& s, const lees_edwards_box& box, double dt,
                               std::uint64_t step) {
  { field.accumulate(s, box, dt, step) } -> std::same_as<force_totals>;
};

// The sum of several force fields, evaluated in order.
template <force_field... Fields>
struct composite_field {
  std::tuple<Fields...> fields;

  force_totals accumulate(particle_state& s, const lees_edwards_box& box, double dt, std::uint64_t step) {
    force_totals total;
    std::apply([&](auto&... f) { ((total += f.accumulate(s, box, dt, step)), ...); }, fields);
    return total;
  }
};

}  // namespace edwards
