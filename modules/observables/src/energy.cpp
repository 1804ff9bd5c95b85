#include "edwards/observables/energy.hpp"

#include <stdexcept>

namespace edwards {

energies measure_energies(const particle_state& s, const lees_edwards_box& box, const force_totals& forces) {
  energies e;
  e.elastic = forces.energy;
  e.elastic_per_grain = s.n() > 0 ? forces.energy / static_cast<double>(s.n()) : 0.0;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const vec3 v = s.v.col(i);
    vec3 peculiar = v;
    peculiar.y() -= box.streaming_velocity(s.x(2, i));
    e.kinetic += 0.5 * s.mass[i] * v.squaredNorm();
    e.kinetic_peculiar += 0.5 * s.mass[i] * peculiar.squaredNorm();
    e.kinetic_rotational += 0.5 * s.inertia[i] * s.w.col(i).squaredNorm();
  }
  return e;
}

void energy::sample(const observation& obs) {
  if (!obs.forces)
    throw std::invalid_argument("energy: observation.forces is null (accepted: the totals of the last force evaluation)");
  const auto e = measure_energies(obs.state, obs.box, *obs.forces);
  Eigen::RowVectorXd row(5);
  row << e.elastic, e.elastic_per_grain, e.kinetic, e.kinetic_peculiar, e.kinetic_rotational;
  series_.append(static_cast<long long>(obs.step), obs.time, row);
}

}  // namespace edwards
