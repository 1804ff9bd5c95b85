#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "edwards/forces/force_field.hpp"

namespace edwards {

// The response perturbation: from start_step on, a constant force f eps_i along one axis on
// every grain i. The signs come from the response observable (balanced_signs), so the net force
// is zero: with periodic boundaries and only inter-grain damping a net force would accelerate
// the whole packing forever; set() refuses signs that do not sum to zero. It is an external
// field: it adds no energy, virial or contacts to the totals. The force acts in every
// evaluation with step >= start_step (dem_dynamics evaluates forces at the step just reached).
class perturbation_force {
 public:
  void set(double amplitude, int axis, std::vector<double> eps, std::uint64_t start_step) {
    if (!std::isfinite(amplitude))
      throw std::invalid_argument("perturbation_force: amplitude = " + std::to_string(amplitude) +
                                  " (accepted: finite)");
    if (axis < 0 || axis > 2)
      throw std::invalid_argument("perturbation_force: axis = " + std::to_string(axis) +
                                  " (accepted: 0 = x, 1 = y, 2 = z)");
    double sum = 0.0, scale = 0.0;
    for (const double e : eps) {
      if (!std::isfinite(e)) throw std::invalid_argument("perturbation_force: eps contains a non-finite value");
      sum += e;
      scale += std::abs(e);
    }
    if (std::abs(sum) > 1e-12 * (scale + 1.0))
      throw std::invalid_argument("perturbation_force: sum of eps = " + std::to_string(sum) +
                                  " (accepted: 0, so that the net force vanishes)");
    amplitude_ = amplitude;
    axis_ = axis;
    eps_ = std::move(eps);
    start_ = start_step;
    on_ = true;
  }
  void clear() {
    on_ = false;
    eps_.clear();
  }

  [[nodiscard]] bool active(std::uint64_t step) const { return on_ && step >= start_; }
  [[nodiscard]] double amplitude() const { return amplitude_; }
  [[nodiscard]] int axis() const { return axis_; }
  [[nodiscard]] const std::vector<double>& signs() const { return eps_; }
  [[nodiscard]] std::uint64_t start_step() const { return start_; }

  force_totals accumulate(particle_state& s, const lees_edwards_box& /*box*/, double /*dt*/, std::uint64_t step) {
    if (!active(step)) return {};
    if (eps_.size() != s.size())
      throw std::invalid_argument("perturbation_force: " + std::to_string(eps_.size()) + " signs for " +
                                  std::to_string(s.size()) + " grains (accepted: one per grain)");
    const auto a = static_cast<Eigen::Index>(axis_);
    for (Eigen::Index i = 0; i < s.n(); ++i) s.f(a, i) += amplitude_ * eps_[static_cast<std::size_t>(i)];
    return {};
  }

 private:
  double amplitude_ = 0.0;
  int axis_ = 0;
  std::vector<double> eps_;
  std::uint64_t start_ = 0;
  bool on_ = false;
};

static_assert(force_field<perturbation_force>);

}  // namespace edwards
