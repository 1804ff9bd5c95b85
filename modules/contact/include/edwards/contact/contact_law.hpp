#pragma once
#include <concepts>
#include <cstddef>

#include "edwards/core/types.hpp"

namespace edwards {

// Everything a contact law may need about one touching pair, computed once in the pair loop.
struct contact_geometry {
  vec3 n;           // unit normal, from j to i
  double delta;     // overlap R_i + R_j - d (> 0)
  double r_i, r_j;  // radii
  double r_eff;     // R_i R_j / (R_i + R_j)
  double m_eff;     // m_i m_j / (m_i + m_j)
  double v_n;       // normal relative velocity (v_ij . n); negative while approaching
  vec3 v_t;         // tangential relative velocity at the contact point
  double dt;        // time step, for the tangential history increment
};

// The same quantities on plain doubles, for one lane of the pair loop's blocks of contacts. The
// loop evaluates a block of these in one loop that GCC vectorises: it does so only on plain
// doubles (Eigen's fixed 3-vectors block its loop vectoriser) and on branch-free code (selects
// instead of ifs). docs/performance.md says why and what it gains.
struct contact_lane {
  double n[3];
  double delta;
  double r_i, r_j;
  double r_eff;
  double m_eff;
  double v_n;
  double v_t[3];
  double dt;
};

[[nodiscard]] inline contact_lane lane_of(const contact_geometry& g) {
  return {{g.n.x(), g.n.y(), g.n.z()}, g.delta, g.r_i, g.r_j, g.r_eff, g.m_eff, g.v_n, {g.v_t.x(), g.v_t.y(), g.v_t.z()},
          g.dt};
}

// What a law returns: the total force on i (j gets the opposite), its tangential part (for the
// torques -R_i n x F_t and -R_j n x F_t) and the elastic energy stored in the contact.
struct contact_force {
  vec3 force;
  vec3 tangential;
  double energy;
  double normal_elastic;  // |F_n| from the elastic part alone (for stress and E_block)
};

// The normal elastic part: the force magnitude, the contact radius and the stored energy.
struct normal_response {
  double force;      // repulsive magnitude along +n on i
  double stiffness;  // d force / d delta
  double a;          // contact radius sqrt(R_eff delta)
  double energy;
};

// contact_force on plain doubles, for a lane.
struct lane_force {
  double force[3];
  double tangential[3];
  double energy;
  double normal_elastic;
};

template <class N>
concept normal_model = requires(const N& law, double delta, double r_eff) {
  { law.evaluate(delta, r_eff) } -> std::same_as<normal_response>;  // pure function of overlap
};

// Damping coefficients gamma_n, gamma_t for the force -gamma v at this contact.
struct damping_coefficients {
  double normal;
  double tangential;
};

template <class D>
concept damping_model = requires(const D& law, const contact_geometry& g, const normal_response& nr) {
  { law.coefficients(g, nr) } -> std::same_as<damping_coefficients>;
};
// A damping that needs no more of the contact than m_eff can be evaluated in a lane.
template <class D>
concept lane_damping_model = damping_model<D> && requires(const D& law, double m_eff, const normal_response& nr) {
  { law.coefficients(m_eff, nr) } -> std::same_as<damping_coefficients>;
};

// The tangential part owns a per-contact history (possibly empty); it receives the normal force
// (for the Coulomb cap) and the tangential damping coefficient, and returns F_t on i.
template <class T>
concept tangential_model = std::default_initializable<typename T::history> &&
    requires(const T& law, const contact_geometry& g, const normal_response& nr, double fn_total,
             double gamma_t, typename T::history& h) {
      { law.force(g, nr, fn_total, gamma_t, h) } -> std::same_as<vec3>;
      { T::has_history } -> std::convertible_to<bool>;
    };

// A tangential part that can be evaluated in a lane: its history is `lane_state` doubles
// (pack/unpack), and force_lane works on them branch-free, writing F_t on i into ft.
template <class T>
concept lane_tangential_model = tangential_model<T> &&
    requires(const T& law, const contact_lane& g, const normal_response& nr, double fn_total, double gamma_t,
             double* state, double* ft, const typename T::history& hc, typename T::history& h) {
      { T::lane_state } -> std::convertible_to<std::size_t>;
      law.force_lane(g, nr, fn_total, gamma_t, state, ft);
      T::pack(hc, state);
      T::unpack(state, h);
    };

// A complete contact law: anything with a history type and an evaluation. The pair loop is
// written only against this, so a new law never touches it.
template <class L>
concept contact_law = std::default_initializable<typename L::history> &&
    requires(const L& law, const contact_geometry& g, typename L::history& h) {
      { law.evaluate(g, h) } -> std::same_as<contact_force>;
      { L::has_history } -> std::convertible_to<bool>;
    };

// Whether a law (or a tangential part) can give a tangential force, and so needs the grains' spins
// and v_t and gives torques. A part says no with `static constexpr bool tangential_forces = false`
// (frictionless); without the member, yes. The pair loop then skips that work.
template <class L>
[[nodiscard]] constexpr bool has_tangential_forces() {
  if constexpr (requires { L::tangential_forces; })
    return L::tangential_forces;
  else
    return true;
}

// A law the pair loop can evaluate over blocks of contacts on plain doubles (its history packed
// into lane_state doubles). The pair loop requires it; granular_law provides it whenever its
// parts do.
template <class L>
concept lane_contact_law = contact_law<L> &&
    requires(const L& law, const contact_lane& g, double* state, const typename L::history& hc,
             typename L::history& h) {
      { law.evaluate_lane(g, state) } -> std::same_as<lane_force>;
      { L::lane_state } -> std::convertible_to<std::size_t>;
      L::pack(hc, state);
      L::unpack(state, h);
    };

}  // namespace edwards
