#pragma once
#include <Eigen/Core>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// Unwrapped coordinate of every grain along one axis, x + image L. Exact along x (vorticity)
// and z (gradient): a z crossing shifts only y. Along y (flow) it is not: each z crossing also
// shifted y by the Lees-Edwards offset of that moment, which the image counters do not record,
// so axis 1 is refused (std::invalid_argument).
Eigen::ArrayXd unwrapped_coordinate(const particle_state& s, const lees_edwards_box& box, int axis);

// Throws std::invalid_argument unless axis is 0 (x) or 2 (z); `who` names the caller.
void check_unwrappable_axis(int axis, const char* who);

// Mean of `values` over the grains of each species, one entry per species (NaN for a species
// with no counted grain). When `include` is given, only grains with include[i] != 0 count.
Eigen::RowVectorXd species_mean(const particle_state& s, const Eigen::ArrayXd& values,
                                const Eigen::ArrayXd* include = nullptr);

}  // namespace edwards
