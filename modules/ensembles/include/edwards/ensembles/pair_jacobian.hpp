#pragma once
#include "edwards/core/types.hpp"

namespace edwards {

// The derivative of one Hertz pair force with respect to the pair separation.
//
// For r = x_i - x_j, d = |r|, n = r / d, overlap delta = R_i + R_j - d, the force on i is
// g(r) = f(delta) n (f the Hertz magnitude, f' = df/ddelta). With d delta / dr = -n^T and
// dn/dr = (I - n n^T) / d:
//
//     J = dg/dr = -f' n n^T + (f / d) (I - n n^T)          (symmetric; J = -Hessian_r U)
//
// so pushing i into j stiffens along n (-f') while a sideways move tilts the force (f / d).
// Both f and f' vanish at delta = 0, so J is continuous at contact onset.
// J u = (f/d) u - (f' + f/d) (n . u) n, evaluated without forming the matrix.
[[nodiscard]] inline vec3 apply_pair_jacobian(const vec3& n, double stiffness, double force_over_distance,
                                              const vec3& u) {
  return force_over_distance * u - (stiffness + force_over_distance) * n.dot(u) * n;
}

}  // namespace edwards
