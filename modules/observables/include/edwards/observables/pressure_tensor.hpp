#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/observables/archive.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// Pressure tensor sigma = (1/V) [ sum_i m_i v'_i v'_i^T + sum_pairs r_ij (x) F_ij ], with v' the
// velocity minus the streaming profile and r_ij = x_i - x_j, F_ij the force of j on i (as
// force_totals::virial). Positive under compression: a repulsive contact adds F d / V along its
// normal. Under shear with v_y increasing with z, sigma_yz < 0; the shear stress the walls must
// apply is -sigma_yz and the viscosity -sigma_yz / shear_rate. With friction the virial need not
// be symmetric (it is, on average, in steady state); this returns it as it is.
Eigen::Matrix3d measure_pressure_tensor(const particle_state& s, const lees_edwards_box& box,
                                        const Eigen::Matrix3d& virial);

// Series "pressure_tensor" with columns xx, yy, zz, xy, xz, yz (of the symmetric part) and
// pressure = trace / 3. Needs observation.forces (throws std::invalid_argument when null).
class pressure_tensor {
 public:
  void sample(const observation& obs);
  void reset() { *this = pressure_tensor{}; }
  [[nodiscard]] std::string name() const { return "pressure_tensor"; }
  [[nodiscard]] std::vector<series> result() const { return {series_}; }
  void save(archive& a, const std::string& key) const { a.put_series(key, series_); }
  void restore(const archive& a, const std::string& key) { series_ = a.get_series(key, "pressure_tensor"); }

 private:
  series series_{"pressure_tensor", "pressure",
                 "(1/V)[sum m v' v'^T + sum r_ij F_ij^T], symmetric part; yz is the shear component; trace/3",
                 {"xx", "yy", "zz", "xy", "xz", "yz", "pressure"}, {}, {}, {}};
};

static_assert(observable<pressure_tensor>);

}  // namespace edwards
