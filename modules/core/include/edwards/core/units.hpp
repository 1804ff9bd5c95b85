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

  // Converts a value of the named dimension ("length", "time", "force", "energy", "temperature"
  // (an energy, k_B = 1), "pressure", "velocity", "mass", "stress", "rate") from reduced units to
  // SI. Throws on an unknown name.
  [[nodiscard]] double to_si(double value, const std::string& dimension) const;
  [[nodiscard]] double from_si(double value, const std::string& dimension) const;

  // The toolkit's default: R_u = R1 = 0.105 mm (radii 1 and 0.714).
  [[nodiscard]] static unit_system large_radius() { return {}; }
  // The paper's units, as inferred in docs/units.md: R_u = R1 + R2 = 0.18 mm (the mean diameter),
  // same G and rho. A value in these units is 1.714^p times the R1 value, p the power of length
  // in the dimension: temperature / 5.04, force / 2.94, time / 1.714, rate x 1.714.
  [[nodiscard]] static unit_system paper() {
    unit_system u;
    u.length_m = 0.18e-3;
    return u;
  }
  // A value of `dimension` in the reduced units `from`, expressed in the reduced units `to`.
  [[nodiscard]] static double convert(double value, const std::string& dimension, const unit_system& from,
                                      const unit_system& to) {
    return to.from_si(from.to_si(value, dimension), dimension);
  }
  // "reduced" (or "r1"): large_radius(); "paper": paper(). Throws naming the field otherwise.
  [[nodiscard]] static unit_system named(const std::string& name);
};

}  // namespace edwards
