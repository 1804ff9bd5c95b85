#pragma once
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "edwards/forces/force_field.hpp"

namespace edwards {

// One axis of the response perturbation: the signs eps_i of the force f eps_i along it.
struct perturbed_axis {
  int axis = 0;
  std::vector<double> eps;
};

// The response perturbation: from start_step on, a constant force f eps_i along one axis on
// every grain i, or along several axes at once, each with its own signs (fdt's two-axis
// measurement, x and z: in linear response the axes do not mix, since independent signs make
// the cross terms average to zero). The signs come from the response observable
// (balanced_signs), so the net force is zero: with periodic boundaries and only inter-grain
// damping a net force would accelerate the whole packing forever; set() refuses signs that do
// not sum to zero. It is an external field: it adds no energy, virial or contacts to the totals.
// The force acts in every evaluation with step >= start_step (dem_dynamics evaluates forces at
// the step just reached).
class perturbation_force {
 public:
  void set(double amplitude, int axis, std::vector<double> eps, std::uint64_t start_step) {
    std::vector<perturbed_axis> one;
    one.push_back({axis, std::move(eps)});
    set(amplitude, std::move(one), start_step);
  }
  void set(double amplitude, std::vector<perturbed_axis> axes, std::uint64_t start_step) {
    if (!std::isfinite(amplitude))
      throw std::invalid_argument("perturbation_force: amplitude = " + std::to_string(amplitude) +
                                  " (accepted: finite)");
    if (axes.empty() || axes.size() > 3)
      throw std::invalid_argument("perturbation_force: " + std::to_string(axes.size()) +
                                  " axes (accepted: 1 to 3, each once)");
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const int axis = axes[k].axis;
      if (axis < 0 || axis > 2)
        throw std::invalid_argument("perturbation_force: axis = " + std::to_string(axis) +
                                    " (accepted: 0 = x, 1 = y, 2 = z)");
      for (std::size_t j = 0; j < k; ++j)
        if (axes[j].axis == axis)
          throw std::invalid_argument("perturbation_force: axis " + std::to_string(axis) +
                                      " given twice (accepted: each axis once)");
      if (axes[k].eps.size() != axes.front().eps.size())
        throw std::invalid_argument("perturbation_force: the axes have " + std::to_string(axes.front().eps.size()) +
                                    " and " + std::to_string(axes[k].eps.size()) + " signs (accepted: one per grain on every axis)");
      double sum = 0.0, scale = 0.0;
      for (const double e : axes[k].eps) {
        if (!std::isfinite(e)) throw std::invalid_argument("perturbation_force: eps contains a non-finite value");
        sum += e;
        scale += std::abs(e);
      }
      if (std::abs(sum) > 1e-12 * (scale + 1.0))
        throw std::invalid_argument("perturbation_force: sum of eps = " + std::to_string(sum) + " along axis " +
                                    std::to_string(axis) + " (accepted: 0, so that the net force vanishes)");
    }
    amplitude_ = amplitude;
    axes_ = std::move(axes);
    start_ = start_step;
    on_ = true;
  }
  void clear() {
    on_ = false;
    axes_.clear();
  }

  [[nodiscard]] bool active(std::uint64_t step) const { return on_ && step >= start_; }
  [[nodiscard]] double amplitude() const { return amplitude_; }
  // Every perturbed axis, in the order set; axis() and signs() are the first one's (empty: off).
  [[nodiscard]] const std::vector<perturbed_axis>& axes() const { return axes_; }
  [[nodiscard]] int axis() const { return axes_.empty() ? 0 : axes_.front().axis; }
  [[nodiscard]] const std::vector<double>& signs() const { return axes_.empty() ? none_ : axes_.front().eps; }
  [[nodiscard]] std::uint64_t start_step() const { return start_; }

  // Adds the force on grain i (amplitude eps_i along each perturbed axis) to f[0..2], whether or
  // not it is active: the caller decides (the LAMMPS backend's fix external, one atom at a time;
  // accumulate below runs the same products axis by axis over all grains).
  void add_force(std::size_t i, double* f) const {
    for (const auto& ax : axes_) f[ax.axis] += amplitude_ * ax.eps[i];
  }

  force_totals accumulate(particle_state& s, const lees_edwards_box& /*box*/, double /*dt*/, std::uint64_t step) {
    if (!active(step)) return {};
    for (const auto& ax : axes_) {
      if (ax.eps.size() != s.size())
        throw std::invalid_argument("perturbation_force: " + std::to_string(ax.eps.size()) + " signs for " +
                                    std::to_string(s.size()) + " grains (accepted: one per grain)");
      const auto a = static_cast<Eigen::Index>(ax.axis);
      for (Eigen::Index i = 0; i < s.n(); ++i) s.f(a, i) += amplitude_ * ax.eps[static_cast<std::size_t>(i)];
    }
    return {};
  }

 private:
  double amplitude_ = 0.0;
  std::vector<perturbed_axis> axes_;
  std::vector<double> none_;
  std::uint64_t start_ = 0;
  bool on_ = false;
};

static_assert(force_field<perturbation_force>);

}  // namespace edwards
