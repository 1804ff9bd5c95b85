#pragma once
#include <cmath>
#include <numbers>

#include "edwards/contact/contact_law.hpp"

namespace edwards {

// Dissipative forces -gamma_n v_n n and -gamma_t v_t, the paper's viscous damping "proportional to
// the relative normal and tangential velocities". Three ways to set gamma:

// No damping (energy-conserving tests, the LAMMPS force oracle).
struct no_damping {
  [[nodiscard]] damping_coefficients coefficients(double /*m_eff*/, const normal_response&) const { return {0.0, 0.0}; }
  [[nodiscard]] damping_coefficients coefficients(const contact_geometry& g, const normal_response& nr) const {
    return coefficients(g.m_eff, nr);
  }
};

// Constant coefficients.
struct constant_damping {
  double gamma_n = 0.0;
  double gamma_t = 0.0;
  [[nodiscard]] damping_coefficients coefficients(double /*m_eff*/, const normal_response&) const {
    return {gamma_n, gamma_t};
  }
  [[nodiscard]] damping_coefficients coefficients(const contact_geometry& g, const normal_response& nr) const {
    return coefficients(g.m_eff, nr);
  }
};

// Viscoelastic: gamma_n = eta_n a m_eff, gamma_t = ratio gamma_n (LAMMPS' `damping viscoelastic`,
// so a run here and in LAMMPS dissipate alike). The default of the toolkit, eta_n = 0.5, ratio 1.
struct viscoelastic_damping {
  double eta_n = 0.5;
  double tangential_ratio = 1.0;
  [[nodiscard]] damping_coefficients coefficients(double m_eff, const normal_response& nr) const {
    const double gn = eta_n * nr.a * m_eff;
    return {gn, tangential_ratio * gn};
  }
  [[nodiscard]] damping_coefficients coefficients(const contact_geometry& g, const normal_response& nr) const {
    return coefficients(g.m_eff, nr);
  }
};

// Coefficient of restitution e (Tsuji-type, as in LIGGGHTS): gamma = -2 sqrt(5/6) beta sqrt(S m_eff),
// beta = ln e / sqrt(ln^2 e + pi^2), S_n = 1.5 K_n a (normal tangent stiffness), S_t = K_t a.
// For Hertz the realised restitution is close to, not exactly, e (velocity-independent though).
struct restitution_damping {
  double restitution = 0.9;
  double k_t = 4.0 / 1.8;  // K_t of the material, for S_t
  [[nodiscard]] damping_coefficients coefficients(double m_eff, const normal_response& nr) const {
    const double le = std::log(restitution);
    const double beta = le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
    const double c = -2.0 * std::sqrt(5.0 / 6.0) * beta;
    return {c * std::sqrt(nr.stiffness * m_eff), c * std::sqrt(k_t * nr.a * m_eff)};
  }
  [[nodiscard]] damping_coefficients coefficients(const contact_geometry& g, const normal_response& nr) const {
    return coefficients(g.m_eff, nr);
  }
};

}  // namespace edwards
