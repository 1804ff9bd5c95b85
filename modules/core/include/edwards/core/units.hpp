#pragma once
#include <string>

namespace edwards {

// Reduced units: G = 1, rho = 1, length unit R_u. One call converts a reduced quantity to SI.
// The paper leaves R_u open; it is a recorded choice (default: the large radius, 0.105 mm).
struct unit_system {
  double length_m = 0.105e-3;          // R_u in metres
  double shear_modulus_pa = 29e9;      // G of glass
  double density_kg_m3 = 2500.0;       // rho of glass

  [[nodiscard]] double time_s() const;      // t0 = sqrt(rho R_u^2 / G)
  [[nodiscard]] double force_n() const;     // G R_u^2
  [[nodiscard]] double energy_j() const;    // G R_u^3
  [[nodiscard]] double pressure_pa() const; // G
  [[nodiscard]] double velocity_m_s() const;
  [[nodiscard]] double mass_kg() const;     // rho R_u^3

  // Converts a value of the named dimension ("length", "time", "force", "energy", "pressure",
  // "velocity", "mass", "stress", "rate") from reduced units to SI. Throws on an unknown name.
  [[nodiscard]] double to_si(double value, const std::string& dimension) const;
  [[nodiscard]] double from_si(double value, const std::string& dimension) const;
};

}  // namespace edwards
