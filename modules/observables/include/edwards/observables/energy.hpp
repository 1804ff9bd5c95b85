#pragma once
#include <string>
#include <vector>

#include "edwards/observables/archive.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// Energies of one state: the elastic (deformation) energy E of the last force evaluation, total
// and per grain, and the kinetic energies: translational (1/2) sum m |v|^2, the same with the
// streaming profile removed from v (what the shear does not impose), and rotational (1/2) sum I |w|^2.
struct energies {
  double elastic = 0.0;
  double elastic_per_grain = 0.0;
  double kinetic = 0.0;
  double kinetic_peculiar = 0.0;
  double kinetic_rotational = 0.0;
};
energies measure_energies(const particle_state& s, const lees_edwards_box& box, const force_totals& forces);

// Series "energy" with columns E, E_per_grain, K, K_peculiar, K_rot. Needs observation.forces
// (throws std::invalid_argument when it is null).
class energy {
 public:
  void sample(const observation& obs);
  void reset() { *this = energy{}; }
  [[nodiscard]] std::string name() const { return "energy"; }
  [[nodiscard]] std::vector<series> result() const { return {series_}; }
  void save(archive& a, const std::string& key) const { a.put_series(key, series_); }
  void restore(const archive& a, const std::string& key) { series_ = a.get_series(key, "energy"); }

 private:
  series series_{"energy", "energy",
                 "elastic energy E (total, per grain), kinetic energy (total, streaming profile removed, rotational)",
                 {"E", "E_per_grain", "K", "K_peculiar", "K_rot"}, {}, {}, {}};
};

static_assert(observable<energy>);

}  // namespace edwards
