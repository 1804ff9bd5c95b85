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

  // Written on scalars (the same operations in the same order as the vector form): inlined in
  // the pair loop, Eigen's two-wide packets fit 3-vectors badly.
  [[nodiscard]] vec3 force(const contact_geometry& g, const normal_response& nr, double fn_total,
                           double gamma_t, history& h) const {
    double xi[3] = {h.xi[0], h.xi[1], h.xi[2]};
    rotate_into_tangent_plane(xi, g.n.data());
    const double vt[3] = {g.v_t[0], g.v_t[1], g.v_t[2]};
    for (int k = 0; k < 3; ++k) xi[k] += vt[k] * g.dt;
    const double kt = k_t * nr.a;
    double ft[3];
    for (int k = 0; k < 3; ++k) ft[k] = -kt * xi[k] - gamma_t * vt[k];
    const double cap = mu * std::abs(fn_total);
    const double ft2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
    if (ft2 > cap * cap) {
      // Sliding is common in a sheared packing: one division for 1/k_t, not one per component.
      const double scale = ft2 > 0.0 ? cap / std::sqrt(ft2) : 0.0;
      const double inv_kt = kt > 0.0 ? 1.0 / kt : 0.0;
      for (int k = 0; k < 3; ++k) {
        ft[k] *= scale;
        xi[k] = -(ft[k] + gamma_t * vt[k]) * inv_kt;
      }
    }
    h.xi = vec3(xi[0], xi[1], xi[2]);
    return vec3(ft[0], ft[1], ft[2]);
  }

  // Removes the normal component of xi and restores its length.
  static void rotate_into_tangent_plane(double* xi, const double* n) {
    const double before = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    if (before == 0.0) return;
    const double dn = n[0] * xi[0] + n[1] * xi[1] + n[2] * xi[2];
    for (int k = 0; k < 3; ++k) xi[k] -= dn * n[k];
    const double after = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    if (after > 0.0) {
      const double q = std::sqrt(before / after);
      for (int k = 0; k < 3; ++k) xi[k] *= q;
    }
  }
  static void rotate_into_tangent_plane(vec3& xi, const vec3& n) { rotate_into_tangent_plane(xi.data(), n.data()); }
};

}  // namespace edwards
