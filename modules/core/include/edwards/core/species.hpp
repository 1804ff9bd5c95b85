#pragma once
#include <numbers>
#include <string>
#include <vector>

namespace edwards {

// Elastic and mass properties of the grain material, in reduced units (G = 1, rho = 1 by default).
struct material {
  double shear_modulus = 1.0;
  double poisson_ratio = 0.2;
  double density = 1.0;
};

// One kind of grain. Mass and moment of inertia follow from the radius and the density.
struct species {
  std::string name;
  double radius = 1.0;
  double mass = 0.0;
  double inertia = 0.0;  // solid sphere: (2/5) m R^2

  static species sphere(std::string name, double radius, double density) {
    const double m = 4.0 / 3.0 * std::numbers::pi * density * radius * radius * radius;
    return {std::move(name), radius, m, 0.4 * m * radius * radius};
  }
};

// The paper's binary mixture: radii 0.105 mm and 0.075 mm, in units of the large radius.
inline std::vector<species> paper_species(double density = 1.0) {
  return {species::sphere("large", 1.0, density), species::sphere("small", 0.075 / 0.105, density)};
}

}  // namespace edwards
