#include "edwards/observables/kinetic_temperature.hpp"

#include "edwards/observables/unwrap.hpp"

namespace edwards {

namespace {

// v' = v minus the streaming profile along y.
coords peculiar_velocities(const particle_state& s, const lees_edwards_box& box) {
  coords v = s.v;
  for (Eigen::Index i = 0; i < s.n(); ++i) v(1, i) -= box.streaming_velocity(s.x(2, i));
  return v;
}

// Per species mean of m |v - <v>_s|^2 over the rows `dims` of v.
Eigen::RowVectorXd fluctuation(const particle_state& s, const coords& v, Eigen::Index first, Eigen::Index dims) {
  Eigen::RowVectorXd total = Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(s.species_table.size()));
  for (Eigen::Index k = first; k < first + dims; ++k) {
    const Eigen::ArrayXd c = v.row(k).transpose().array();
    const Eigen::RowVectorXd mean = species_mean(s, c);
    Eigen::ArrayXd e(s.n());
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const double d = c[i] - mean[s.type[static_cast<std::size_t>(i)]];
      e[i] = s.mass[i] * d * d;
    }
    total += species_mean(s, e);
  }
  return total;
}

}  // namespace

species_temperatures measure_kinetic_temperatures(const particle_state& s, const lees_edwards_box& box) {
  species_temperatures t;
  t.x = fluctuation(s, s.v, 0, 1);
  t.translational = fluctuation(s, peculiar_velocities(s, box), 0, 3) / 3.0;
  const Eigen::ArrayXd spin = s.inertia * s.w.colwise().squaredNorm().transpose().array();
  t.rotational = species_mean(s, spin) / 3.0;
  return t;
}

void kinetic_temperature::sample(const observation& obs) {
  if (x_.columns.empty()) {
    for (const auto& sp : obs.state.species_table) x_.columns.push_back(sp.name);
    translational_.columns = rotational_.columns = x_.columns;
  }
  const auto t = measure_kinetic_temperatures(obs.state, obs.box);
  const auto step = static_cast<long long>(obs.step);
  x_.append(step, obs.time, t.x);
  translational_.append(step, obs.time, t.translational);
  rotational_.append(step, obs.time, t.rotational);
}

}  // namespace edwards
