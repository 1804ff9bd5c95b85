#pragma once
#include <cmath>
#include <cstddef>

#include "edwards/contact/contact_law.hpp"

namespace edwards {

// No tangential force: frictionless spheres (mu = 0), no history stored at all.
struct frictionless {
  struct history {};
  static constexpr bool has_history = false;
  static constexpr bool tangential_forces = false;
  static constexpr std::size_t lane_state = 0;
  [[nodiscard]] vec3 force(const contact_geometry&, const normal_response&, double, double, history&) const {
    return vec3::Zero();
  }
  void force_lane(const contact_lane&, const normal_response&, double, double, double*, double* ft) const {
    ft[0] = ft[1] = ft[2] = 0.0;
  }
  static void pack(const history&, double*) {}
  static void unpack(const double*, history&) {}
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

  static constexpr std::size_t lane_state = 3;  // xi
  static void pack(const history& h, double* state) {
    for (int k = 0; k < 3; ++k) state[k] = h.xi[k];
  }
  static void unpack(const double* state, history& h) { h.xi = vec3(state[0], state[1], state[2]); }

  [[nodiscard]] vec3 force(const contact_geometry& g, const normal_response& nr, double fn_total, double gamma_t,
                           history& h) const {
    double xi[3];
    pack(h, xi);
    double ft[3];
    force_lane(lane_of(g), nr, fn_total, gamma_t, xi, ft);
    unpack(xi, h);
    return vec3(ft[0], ft[1], ft[2]);
  }

  // The law on plain doubles and without branches (selects; both sides computed, denominators
  // kept away from zero where their side is not selected), so that the pair loop's block of
  // lanes vectorises. The same operations in the same order as the branching form, so the same
  // bits. xi is the history, updated in place; F_t on i goes to ft.
  void force_lane(const contact_lane& g, const normal_response& nr, double fn_total, double gamma_t, double* xi,
                  double* ft) const {
    rotate_into_tangent_plane(xi, g.n);
    for (int k = 0; k < 3; ++k) xi[k] += g.v_t[k] * g.dt;
    const double kt = k_t * nr.a;
    for (int k = 0; k < 3; ++k) ft[k] = -kt * xi[k] - gamma_t * g.v_t[k];
    const double cap = mu * std::abs(fn_total);
    const double ft2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
    // Sliding (common in a sheared packing): F_t capped at mu |F_n|, xi reset to match; one
    // division for 1/k_t, not one per component.
    // The divisions are unconditional, their results selected: a division on one side of a
    // branch may trap, and GCC does not vectorise it. Where a lane does not use its quotient
    // (ft2 = 0 or kt = 0) it may be inf or NaN; nothing here enables floating-point traps.
    const bool slides = ft2 > cap * cap;  // implies ft2 > 0
    const double scale = cap / std::sqrt(ft2);
    const double inv_kt_any = 1.0 / kt;
    const double inv_kt = kt > 0.0 ? inv_kt_any : 0.0;
    for (int k = 0; k < 3; ++k) {
      const double capped = ft[k] * scale;
      const double reset = -(capped + gamma_t * g.v_t[k]) * inv_kt;
      ft[k] = slides ? capped : ft[k];
      xi[k] = slides ? reset : xi[k];
    }
  }

  // Removes the normal component of xi and restores its length (branch-free, as above).
  static void rotate_into_tangent_plane(double* xi, const double* n) {
    const double before = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    const double dn = n[0] * xi[0] + n[1] * xi[1] + n[2] * xi[2];
    double in_plane[3];
    for (int k = 0; k < 3; ++k) in_plane[k] = xi[k] - dn * n[k];
    const double after = in_plane[0] * in_plane[0] + in_plane[1] * in_plane[1] + in_plane[2] * in_plane[2];
    const bool rescale = after > 0.0;
    const double q = std::sqrt(before / after);  // unconditional, as in force_lane; unused unless rescale
    for (int k = 0; k < 3; ++k) {
      const double scaled = in_plane[k] * q;  // computed outside the select (see force_lane)
      const double rotated = rescale ? scaled : in_plane[k];
      xi[k] = before == 0.0 ? xi[k] : rotated;  // a zero history stays as it is
    }
  }
  static void rotate_into_tangent_plane(vec3& xi, const vec3& n) { rotate_into_tangent_plane(xi.data(), n.data()); }
};

}  // namespace edwards
