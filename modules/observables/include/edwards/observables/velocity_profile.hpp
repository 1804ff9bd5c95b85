#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/observables/archive.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// Least-squares line v = slope z + intercept through the points whose v is not NaN (empty
// bins), and the rms deviation of those points from it. Fewer than two points: all NaN.
struct linear_fit {
  double slope;
  double intercept;
  double rms_deviation;
  std::size_t points = 0;
};
linear_fit fit_linear_profile(const Eigen::VectorXd& z, const Eigen::VectorXd& v);

// Mean flow velocity v_y(z) in n_bins equal slabs of the gradient direction z, averaged over all
// grains and samples that fell in each slab. A homogeneous shear gives a straight line of slope
// shear_rate; a shear band shows as a kink (a large rms deviation from the fitted line).
class velocity_profile {
 public:
  explicit velocity_profile(std::size_t n_bins = 10);
  void sample(const observation& obs);
  void reset();
  [[nodiscard]] std::string name() const { return "velocity_profile"; }
  // Single-row series: "velocity_profile" (mean v_y per bin, columns bin_<k>),
  // "velocity_profile_z" (bin centres) and "velocity_profile_fit" (shear_rate, intercept,
  // rms_deviation), at the last sample's step and time.
  [[nodiscard]] std::vector<series> result() const;
  // The bins' sums and counts and the last sample's clock; restore refuses another bin count.
  void save(archive& a, const std::string& key) const;
  void restore(const archive& a, const std::string& key);

  [[nodiscard]] std::size_t bins() const { return static_cast<std::size_t>(sum_.size()); }
  [[nodiscard]] Eigen::VectorXd mean() const;         // NaN in bins nothing fell into
  [[nodiscard]] Eigen::VectorXd bin_centres() const;  // for the box length of the last sample
  [[nodiscard]] const Eigen::VectorXd& counts() const { return count_; }
  // The effective shear rate (slope) and the deviation from a linear profile.
  [[nodiscard]] linear_fit fit() const { return fit_linear_profile(bin_centres(), mean()); }

 private:
  Eigen::VectorXd sum_, count_;
  double length_ = 0.0;
  std::uint64_t samples_ = 0;
  long long last_step_ = 0;
  double last_time_ = 0.0;
};

static_assert(observable<velocity_profile>);

}  // namespace edwards
