#pragma once
#include <cmath>

#include "edwards/contact/contact_law.hpp"

namespace edwards {

// No tangential force: frictionless spheres (mu = 0), no history stored at all.
struct frictionless {
  struct history {};
  static constexpr bool has_history = false;
  [[nodiscard]] vec3 force(const contact_geometry&, const normal_response&, double, double, history&) const {
    return vec3::Zero();
  }
};

// Mindlin tangential spring with Coulomb sliding.
//
// History: the tangential displacement xi, integrated from the relative tangential velocity
// while the contact lasts. Each step it is first rotated into the current tangent plane with
// its magnitude kept, then incremented by v_t dt. The elastic force is F_t = -k_t xi with
// k_t = K_t a, K_t = 4G/(2-nu) (the paper's dF_t = k_t (R w)^(1/2) ds).
//
// Unloading: storing the displacement, not the force, means that when a shrinks the spring force
// scales by a_new/a_old. At fixed a the spring is conservative in xi, so no closed loop in xi
// creates energy. (LAMMPS' `tangential mindlin` stores the same quantity; see docs/lammps.md.)
//
// Coulomb: if |F_t| (spring plus damping) exceeds mu |F_n|, F_t is scaled to mu |F_n| and xi is
// reset so that the spring alone reproduces the capped force minus the damping.
struct mindlin_coulomb {
  double k_t = 4.0 / 1.8;
  double mu = 0.3;

  struct history {
    vec3 xi = vec3::Zero();
  };
  static constexpr bool has_history = true;

  static mindlin_coulomb from_material(double shear_modulus, double poisson_ratio, double friction) {
    return {4.0 * shear_modulus / (2.0 - poisson_ratio), friction};
  }

  [[nodiscard]] vec3 force(const contact_geometry& g, const normal_response& nr, double fn_total,
                           double gamma_t, history& h) const {
    rotate_into_tangent_plane(h.xi, g.n);
    h.xi += g.v_t * g.dt;
    const double kt = k_t * nr.a;
    vec3 ft = -kt * h.xi - gamma_t * g.v_t;
    const double cap = mu * std::abs(fn_total);
    const double ft2 = ft.squaredNorm();
    if (ft2 > cap * cap) {
      const double scale = ft2 > 0.0 ? cap / std::sqrt(ft2) : 0.0;
      ft *= scale;
      h.xi = kt > 0.0 ? vec3(-(ft + gamma_t * g.v_t) / kt) : vec3::Zero();
    }
    return ft;
  }

  // Removes the normal component of xi and restores its length.
  static void rotate_into_tangent_plane(vec3& xi, const vec3& n) {
    const double before = xi.squaredNorm();
    if (before == 0.0) return;
    xi -= n.dot(xi) * n;
    const double after = xi.squaredNorm();
    if (after > 0.0) xi *= std::sqrt(before / after);
  }
};

}  // namespace edwards
