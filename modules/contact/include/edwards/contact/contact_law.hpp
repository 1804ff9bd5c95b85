#pragma once
#include <concepts>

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

// The tangential part owns a per-contact history (possibly empty); it receives the normal force
// (for the Coulomb cap) and the tangential damping coefficient, and returns F_t on i.
template <class T>
concept tangential_model = std::default_initializable<typename T::history> &&
    requires(const T& law, const contact_geometry& g, const normal_response& nr, double fn_total,
             double gamma_t, typename T::history& h) {
      { law.force(g, nr, fn_total, gamma_t, h) } -> std::same_as<vec3>;
      { T::has_history } -> std::convertible_to<bool>;
    };

// A complete contact law: anything with a history type and an evaluation. The pair loop is
// written only against this, so a new law never touches it.
template <class L>
concept contact_law = std::default_initializable<typename L::history> &&
    requires(const L& law, const contact_geometry& g, typename L::history& h) {
      { law.evaluate(g, h) } -> std::same_as<contact_force>;
      { L::has_history } -> std::convertible_to<bool>;
    };

}  // namespace edwards
