#pragma once
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/species.hpp"

namespace edwards {

// The Hertz contact time at a working pressure, the clock every time step is measured against.
//
// A packing at pressure p, volume fraction phi and coordination z carries a mean contact force
// F = 4 pi R^2 p / (z phi) (from p = z phi F 2R / (6 v_grain) for equal spheres). The stiffest,
// lightest pair (two grains of the smallest species) then has overlap delta from
// F = K_n sqrt(R_eff) delta^(3/2), stiffness k = (3/2) K_n sqrt(R_eff delta), and the linearised
// half period t_c = pi sqrt(m_eff / k). Forces fluctuate around the mean, so steps are a small
// fraction of t_c (default 1/50) and anything above t_c / 10 is refused.
struct contact_time_estimate {
  double contact_time;  // t_c
  double overlap;       // typical delta of the smallest pair
  double force;         // mean contact force
};

inline contact_time_estimate hertz_contact_time(const std::vector<species>& table, const contact_parameters& p,
                                                double pressure, double fraction = 0.64, double coordination = 6.0) {
  if (table.empty()) throw std::invalid_argument("hertz_contact_time: empty species table");
  if (!(pressure > 0.0))
    throw std::invalid_argument(fmt::format("pressure = {} is out of range; accepted: > 0", pressure));
  const species* small = &table.front();
  for (const auto& s : table)
    if (s.radius < small->radius) small = &s;
  const double r = small->radius;
  const double force = 4.0 * std::numbers::pi * r * r * pressure / (coordination * fraction);
  const double r_eff = 0.5 * r;
  const double delta = std::pow(force / (p.k_n() * std::sqrt(r_eff)), 2.0 / 3.0);
  const double k = 1.5 * p.k_n() * std::sqrt(r_eff * delta);
  const double m_eff = 0.5 * small->mass;
  return {std::numbers::pi * std::sqrt(m_eff / k), delta, force};
}

inline constexpr double default_dt_fraction = 1.0 / 50.0;
inline constexpr double max_dt_fraction = 1.0 / 10.0;

// Throws, naming the field, when dt is not in (0, t_c / 10].
inline void check_time_step(double dt, const contact_time_estimate& t, double pressure) {
  const double limit = max_dt_fraction * t.contact_time;
  if (!(dt > 0.0) || dt > limit)
    throw std::invalid_argument(fmt::format(
        "dt = {:.6g} is unstable: the Hertz contact time at pressure {:.4g} is t_c = {:.4g}; accepted: (0, {:.4g}] "
        "(t_c / 10; default t_c / 50 = {:.4g})",
        dt, pressure, t.contact_time, limit, default_dt_fraction * t.contact_time));
}

}  // namespace edwards
