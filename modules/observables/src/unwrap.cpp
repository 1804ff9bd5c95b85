#include "edwards/observables/unwrap.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace edwards {

void check_unwrappable_axis(int axis, const char* who) {
  if (axis == 0 || axis == 2) return;
  throw std::invalid_argument(std::string(who) + ": axis = " + std::to_string(axis) +
                              " is not supported (accepted: 0 = x, 2 = z; y, the flow direction, "
                              "cannot be unwrapped exactly under Lees-Edwards)");
}

Eigen::ArrayXd unwrapped_coordinate(const particle_state& s, const lees_edwards_box& box, int axis) {
  check_unwrappable_axis(axis, "unwrapped_coordinate");
  const auto a = static_cast<Eigen::Index>(axis);
  return s.x.row(a).transpose().array() + box.length() * s.image.row(a).transpose().array().cast<double>();
}

Eigen::RowVectorXd species_mean(const particle_state& s, const Eigen::ArrayXd& values, const Eigen::ArrayXd* include) {
  const auto n_species = static_cast<Eigen::Index>(s.species_table.size());
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(n_species);
  Eigen::RowVectorXd count = Eigen::RowVectorXd::Zero(n_species);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    if (include && (*include)[i] == 0.0) continue;
    const auto t = static_cast<Eigen::Index>(s.type[static_cast<std::size_t>(i)]);
    sum[t] += values[i];
    count[t] += 1.0;
  }
  for (Eigen::Index t = 0; t < n_species; ++t)
    sum[t] = count[t] > 0.0 ? sum[t] / count[t] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

}  // namespace edwards
