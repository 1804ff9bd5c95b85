#include "edwards/core/units.hpp"

#include <cmath>
#include <stdexcept>

namespace edwards {

double unit_system::time_s() const {
  return std::sqrt(density_kg_m3 * length_m * length_m / shear_modulus_pa);
}
double unit_system::force_n() const { return shear_modulus_pa * length_m * length_m; }
double unit_system::energy_j() const { return force_n() * length_m; }
double unit_system::pressure_pa() const { return shear_modulus_pa; }
double unit_system::velocity_m_s() const { return length_m / time_s(); }
double unit_system::mass_kg() const { return density_kg_m3 * length_m * length_m * length_m; }

double unit_system::to_si(double value, const std::string& dimension) const {
  if (dimension == "length") return value * length_m;
  if (dimension == "time") return value * time_s();
  if (dimension == "rate") return value / time_s();
  if (dimension == "force") return value * force_n();
  if (dimension == "energy" || dimension == "temperature") return value * energy_j();
  if (dimension == "pressure" || dimension == "stress") return value * pressure_pa();
  if (dimension == "velocity") return value * velocity_m_s();
  if (dimension == "mass") return value * mass_kg();
  throw std::invalid_argument("unit_system::to_si: unknown dimension '" + dimension +
                              "' (accepted: length, time, rate, force, energy, temperature, pressure, stress, "
                              "velocity, mass)");
}

unit_system unit_system::named(const std::string& name) {
  if (name == "reduced" || name == "r1") return large_radius();
  if (name == "paper") return paper();
  throw std::invalid_argument("units = '" + name + "' is not accepted; accepted: reduced (R_u = R1 = 0.105 mm), "
                              "paper (R_u = R1 + R2 = 0.18 mm)");
}

double unit_system::from_si(double value, const std::string& dimension) const {
  return value / to_si(1.0, dimension);
}

}  // namespace edwards
