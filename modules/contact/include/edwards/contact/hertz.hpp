#pragma once
#include <cmath>

#include "edwards/contact/contact_law.hpp"

namespace edwards {

// Hertz normal force F_n = K_n sqrt(R_eff) delta^(3/2), K_n = 4G / (3 (1 - nu));
// energy U_n = (2/5) K_n sqrt(R_eff) delta^(5/2). Equal to the paper's (2/3) k_n R^(1/2) w^(3/2).
struct hertz_normal {
  double k_n = 4.0 / (3.0 * 0.8);

  static hertz_normal from_material(double shear_modulus, double poisson_ratio) {
    return {4.0 * shear_modulus / (3.0 * (1.0 - poisson_ratio))};
  }

  [[nodiscard]] normal_response evaluate(double delta, double r_eff) const {
    const double a = std::sqrt(r_eff * delta);
    const double force = k_n * a * delta;
    return {force, 1.5 * k_n * a, a, 0.4 * force * delta};
  }
};

// A linear spring F_n = k delta: not the paper's law, but the simplest example of another one.
struct linear_normal {
  double k = 1.0;
  [[nodiscard]] normal_response evaluate(double delta, double /*r_eff*/) const {
    return {k * delta, k, 1.0, 0.5 * k * delta * delta};
  }
};

}  // namespace edwards
