#pragma once
#include <stdexcept>
#include <string>
#include <utility>

#include "edwards/contact/granular_law.hpp"

namespace edwards {

// The run-time description of a contact law (what the CLI and the files carry). `with_contact_law`
// turns it into one concrete compile-time law and calls the given function with it, so the
// whole simulation below is instantiated for that law with no virtual call per contact.
struct contact_parameters {
  double shear_modulus = 1.0;
  double poisson_ratio = 0.2;
  double friction = 0.0;            // mu; 0 means frictionless Hertz, no tangential force at all
  std::string damping = "viscoelastic";  // none | constant | viscoelastic | restitution
  double eta_n = 0.5;               // viscoelastic: gamma_n = eta_n a m_eff
  double tangential_ratio = 1.0;    // viscoelastic: gamma_t / gamma_n
  double gamma_n = 0.0, gamma_t = 0.0;  // constant
  double restitution = 0.9;         // restitution

  [[nodiscard]] double k_n() const { return 4.0 * shear_modulus / (3.0 * (1.0 - poisson_ratio)); }
  [[nodiscard]] double k_t() const { return 4.0 * shear_modulus / (2.0 - poisson_ratio); }

  // Throws std::invalid_argument naming the field, the value and the accepted range.
  void validate() const;
};

inline void contact_parameters::validate() const {
  auto fail = [](const std::string& field, double value, const std::string& range) {
    throw std::invalid_argument("contact law: " + field + " = " + std::to_string(value) +
                                " is out of range; accepted: " + range);
  };
  if (!(shear_modulus > 0.0)) fail("shear_modulus", shear_modulus, "> 0");
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5)) fail("poisson_ratio", poisson_ratio, "(-1, 0.5)");
  if (!(friction >= 0.0)) fail("friction", friction, ">= 0");
  if (damping == "viscoelastic") {
    if (!(eta_n >= 0.0)) fail("eta_n", eta_n, ">= 0");
    if (!(tangential_ratio >= 0.0)) fail("tangential_ratio", tangential_ratio, ">= 0");
  } else if (damping == "constant") {
    if (!(gamma_n >= 0.0)) fail("gamma_n", gamma_n, ">= 0");
    if (!(gamma_t >= 0.0)) fail("gamma_t", gamma_t, ">= 0");
  } else if (damping == "restitution") {
    if (!(restitution > 0.0 && restitution <= 1.0)) fail("restitution", restitution, "(0, 1]");
  } else if (damping != "none") {
    throw std::invalid_argument("contact law: damping = '" + damping +
                                "' is unknown; accepted: none, constant, viscoelastic, restitution");
  }
}

template <class Damping, class Fn>
decltype(auto) with_tangential(const contact_parameters& p, Damping damping, Fn&& fn) {
  const auto normal = hertz_normal::from_material(p.shear_modulus, p.poisson_ratio);
  if (p.friction == 0.0)
    return fn(granular_law<hertz_normal, Damping, frictionless>{normal, damping, {}});
  return fn(granular_law<hertz_normal, Damping, mindlin_coulomb>{
      normal, damping, mindlin_coulomb::from_material(p.shear_modulus, p.poisson_ratio, p.friction)});
}

// Calls fn(law) with the concrete law described by p. All branches must return the same type.
template <class Fn>
decltype(auto) with_contact_law(const contact_parameters& p, Fn&& fn) {
  p.validate();
  if (p.damping == "none") return with_tangential(p, no_damping{}, std::forward<Fn>(fn));
  if (p.damping == "constant")
    return with_tangential(p, constant_damping{p.gamma_n, p.gamma_t}, std::forward<Fn>(fn));
  if (p.damping == "restitution")
    return with_tangential(p, restitution_damping{p.restitution, p.k_t()}, std::forward<Fn>(fn));
  return with_tangential(p, viscoelastic_damping{p.eta_n, p.tangential_ratio}, std::forward<Fn>(fn));
}

}  // namespace edwards
