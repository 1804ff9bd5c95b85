#include "edwards/observables/pressure_tensor.hpp"

#include <stdexcept>

namespace edwards {

Eigen::Matrix3d measure_pressure_tensor(const particle_state& s, const lees_edwards_box& box,
                                        const Eigen::Matrix3d& virial) {
  Eigen::Matrix3d kinetic = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    vec3 v = s.v.col(i);
    v.y() -= box.streaming_velocity(s.x(2, i));
    kinetic.noalias() += s.mass[i] * v * v.transpose();
  }
  return (kinetic + virial) / box.volume();
}

void pressure_tensor::sample(const observation& obs) {
  if (!obs.forces)
    throw std::invalid_argument(
        "pressure_tensor: observation.forces is null (accepted: the totals of the last force evaluation)");
  const Eigen::Matrix3d p = measure_pressure_tensor(obs.state, obs.box, obs.forces->virial);
  const Eigen::Matrix3d sym = 0.5 * (p + p.transpose());
  Eigen::RowVectorXd row(7);
  row << sym(0, 0), sym(1, 1), sym(2, 2), sym(0, 1), sym(0, 2), sym(1, 2), sym.trace() / 3.0;
  series_.append(static_cast<long long>(obs.step), obs.time, row);
}

}  // namespace edwards
