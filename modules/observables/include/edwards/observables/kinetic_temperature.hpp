#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/observables/archive.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// Kinetic ("granular") temperatures of one state, one entry per species (NaN for an empty one):
//   x:             m_s < (v_x - <v_x>_s)^2 >_s                        (vorticity axis, no mean flow)
//   translational: m_s < |v' - <v'>_s|^2 >_s / 3, v' = v - shear_rate (z - L/2) e_y
//   rotational:    I_s < |w|^2 >_s / 3                                (mean spin not removed)
// Averages are plain means over the species' grains (no N/(N-1) correction).
struct species_temperatures {
  Eigen::RowVectorXd x;
  Eigen::RowVectorXd translational;
  Eigen::RowVectorXd rotational;
};
species_temperatures measure_kinetic_temperatures(const particle_state& s, const lees_edwards_box& box);

// The three temperatures per species at every sample: series "kinetic_temperature_x",
// "kinetic_temperature_3d", "kinetic_temperature_rot", one column per species, unit energy.
class kinetic_temperature {
 public:
  void sample(const observation& obs);
  void reset() { *this = kinetic_temperature{}; }
  [[nodiscard]] std::string name() const { return "kinetic_temperature"; }
  [[nodiscard]] std::vector<series> result() const { return {x_, translational_, rotational_}; }
  void save(archive& a, const std::string& key) const {
    a.put_series(key + ".x", x_);
    a.put_series(key + ".3d", translational_);
    a.put_series(key + ".rot", rotational_);
  }
  void restore(const archive& a, const std::string& key) {
    x_ = a.get_series(key + ".x", "kinetic_temperature_x");
    translational_ = a.get_series(key + ".3d", "kinetic_temperature_3d");
    rotational_ = a.get_series(key + ".rot", "kinetic_temperature_rot");
  }

 private:
  series x_{"kinetic_temperature_x", "energy", "m_s <(v_x - <v_x>_s)^2>_s per species", {}, {}, {}, {}};
  series translational_{"kinetic_temperature_3d", "energy",
                        "m_s <|v' - <v'>_s|^2>_s / 3 per species, v' = v minus the streaming profile",
                        {}, {}, {}, {}};
  series rotational_{"kinetic_temperature_rot", "energy", "I_s <|w|^2>_s / 3 per species", {}, {}, {}, {}};
};

static_assert(observable<kinetic_temperature>);

}  // namespace edwards
