#pragma once
#include "edwards/forces/force_field.hpp"

namespace edwards {

// A drag -rate m (v - v_stream) on every grain: used only while a packing is prepared, to take the
// kinetic energy out of a gas that has no contacts to dissipate it. Never used under shear.
struct background_drag {
  double rate = 0.0;  // 1 / time

  force_totals accumulate(particle_state& s, const lees_edwards_box& box, double, std::uint64_t) const {
    if (rate == 0.0) return {};
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      vec3 v = s.v.col(i);
      v.y() -= box.streaming_velocity(s.x(2, i));
      s.f.col(i) -= rate * s.mass[i] * v;
      s.torque.col(i) -= rate * s.inertia[i] * s.w.col(i);
    }
    return {};
  }
};

}  // namespace edwards
