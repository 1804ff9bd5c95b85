#include "edwards/observables/velocity_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace edwards {

linear_fit fit_linear_profile(const Eigen::VectorXd& z, const Eigen::VectorXd& v) {
  if (z.size() != v.size())
    throw std::invalid_argument("fit_linear_profile: z has " + std::to_string(z.size()) + " points, v " +
                                std::to_string(v.size()));
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  linear_fit fit{nan, nan, nan, 0};
  double sz = 0.0, sv = 0.0;
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    if (std::isnan(v[k])) continue;
    sz += z[k];
    sv += v[k];
    ++fit.points;
  }
  if (fit.points < 2) return fit;
  const double np = static_cast<double>(fit.points);
  const double mz = sz / np, mv = sv / np;
  double szz = 0.0, szv = 0.0;
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    if (std::isnan(v[k])) continue;
    szz += (z[k] - mz) * (z[k] - mz);
    szv += (z[k] - mz) * (v[k] - mv);
  }
  fit.slope = szv / szz;
  fit.intercept = mv - fit.slope * mz;
  double ss = 0.0;
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    if (std::isnan(v[k])) continue;
    const double r = v[k] - (fit.slope * z[k] + fit.intercept);
    ss += r * r;
  }
  fit.rms_deviation = std::sqrt(ss / np);
  return fit;
}

velocity_profile::velocity_profile(std::size_t n_bins) {
  if (n_bins == 0) throw std::invalid_argument("velocity_profile: n_bins = 0 (accepted: >= 1)");
  sum_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_bins));
  count_ = sum_;
}

void velocity_profile::sample(const observation& obs) {
  const auto& s = obs.state;
  length_ = obs.box.length();
  const auto n = sum_.size();
  const double per_length = static_cast<double>(n) / length_;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    // Wrapped z is in [0, L); the clamp guards against z == L by rounding.
    const auto k = std::clamp(static_cast<Eigen::Index>(std::floor(s.x(2, i) * per_length)), Eigen::Index{0}, n - 1);
    sum_[k] += s.v(1, i);
    count_[k] += 1.0;
  }
  ++samples_;
  last_step_ = static_cast<long long>(obs.step);
  last_time_ = obs.time;
}

void velocity_profile::reset() {
  sum_.setZero();
  count_.setZero();
  length_ = 0.0;
  samples_ = 0;
  last_step_ = 0;
  last_time_ = 0.0;
}

void velocity_profile::save(archive& a, const std::string& key) const {
  Eigen::MatrixXd bins(sum_.size(), 2);
  bins.col(0) = sum_;
  bins.col(1) = count_;
  a.put(key + ".bins", std::move(bins));
  a.put_integers(key + ".counters", {static_cast<std::int64_t>(samples_), last_step_});
  Eigen::MatrixXd scalars(1, 2);
  scalars << length_, last_time_;
  a.put(key + ".scalars", std::move(scalars));
}

void velocity_profile::restore(const archive& a, const std::string& key) {
  const auto& bins = a.matrix(key + ".bins", sum_.size(), 2);
  const auto counters = a.get_integers(key + ".counters");
  const auto& scalars = a.matrix(key + ".scalars", 1, 2);
  if (counters.size() != 2 || counters[0] < 0)
    throw std::invalid_argument("archive: '" + key + ".counters' is not [samples >= 0, last step]");
  sum_ = bins.col(0);
  count_ = bins.col(1);
  samples_ = static_cast<std::uint64_t>(counters[0]);
  last_step_ = counters[1];
  length_ = scalars(0, 0);
  last_time_ = scalars(0, 1);
}

Eigen::VectorXd velocity_profile::mean() const {
  Eigen::VectorXd m(sum_.size());
  for (Eigen::Index k = 0; k < m.size(); ++k)
    m[k] = count_[k] > 0.0 ? sum_[k] / count_[k] : std::numeric_limits<double>::quiet_NaN();
  return m;
}

Eigen::VectorXd velocity_profile::bin_centres() const {
  const auto n = sum_.size();
  const double width = length_ / static_cast<double>(n);
  return (Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)).array() + 0.5).matrix() * width;
}

std::vector<series> velocity_profile::result() const {
  std::vector<std::string> columns;
  for (std::size_t k = 0; k < bins(); ++k) columns.push_back("bin_" + std::to_string(k));
  series profile{"velocity_profile", "velocity", "mean v_y in equal slabs of z, over all samples", columns, {}, {}, {}};
  series centres{"velocity_profile_z", "length", "slab centres z of velocity_profile", columns, {}, {}, {}};
  series line{"velocity_profile_fit", "",
              "least-squares line through velocity_profile: slope (rate), intercept (velocity), rms (velocity)",
              {"shear_rate", "intercept", "rms_deviation"}, {}, {}, {}};
  if (samples_ > 0) {
    profile.append(last_step_, last_time_, mean().transpose());
    centres.append(last_step_, last_time_, bin_centres().transpose());
    const auto f = fit();
    line.append(last_step_, last_time_, Eigen::RowVector3d(f.slope, f.intercept, f.rms_deviation));
  }
  return {profile, centres, line};
}

}  // namespace edwards
