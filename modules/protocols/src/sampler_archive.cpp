#include "sampler_archive.hpp"

#include <stdexcept>

namespace edwards {

void save_sampler(const auxiliary_langevin& d, archive& a, const std::string& key) {
  const auto& s = d.state();
  a.put(key + ".x", Eigen::MatrixXd(s.x));
  a.put(key + ".v", Eigen::MatrixXd(s.v));
  a.put(key + ".w", Eigen::MatrixXd(s.w));
  a.put(key + ".f", Eigen::MatrixXd(s.f));
  a.put(key + ".torque", Eigen::MatrixXd(s.torque));
  a.put(key + ".image", Eigen::MatrixXd(s.image.cast<double>()));
  const auto& q = d.parameters();
  Eigen::MatrixXd scalars(1, 10);
  scalars << q.t_star, q.t_aux, q.dt, q.gamma, q.dt_safety, d.time(), d.last_dt(), d.box().length(),
      d.box().shear_rate(), d.box().strain();
  a.put(key + ".scalars", std::move(scalars));
  a.put_integers(key + ".counters", {static_cast<std::int64_t>(q.seed), static_cast<std::int64_t>(d.step_count()),
                                     static_cast<std::int64_t>(d.clamped_steps())});
}

auxiliary_langevin restore_sampler(const archive& a, const std::string& key, const particle_state& grains,
                        const auxiliary_field& field) {
  const auto n = grains.n();
  particle_state s = grains;
  s.x = a.matrix(key + ".x", 3, n);
  s.v = a.matrix(key + ".v", 3, n);
  s.w = a.matrix(key + ".w", 3, n);
  s.torque = a.matrix(key + ".torque", 3, n);
  s.image = a.matrix(key + ".image", 3, n).cast<int>();
  const auto& m = a.matrix(key + ".scalars", 1, 10);
  const auto counters = a.get_integers(key + ".counters");
  if (counters.size() != 3 || counters[0] < 0 || counters[1] < 0 || counters[2] < 0)
    throw std::invalid_argument("checkpoint: '" + key + ".counters' is not [seed, step, clamped] >= 0");
  if (!(m.allFinite() && m(0, 7) > 0.0))
    throw std::invalid_argument("checkpoint: '" + key + ".scalars' holds a non-finite value or a box length <= 0");
  auxiliary_langevin_parameters lp;
  lp.t_star = m(0, 0);
  lp.t_aux = m(0, 1);
  lp.dt = m(0, 2);
  lp.gamma = m(0, 3);
  lp.dt_safety = m(0, 4);
  lp.seed = static_cast<std::uint64_t>(counters[0]);
  // The constructor evaluates the field at the saved positions and weights, as the last step of
  // the saved run did; the saved forces are then put back as they were.
  auxiliary_langevin d(std::move(s), lees_edwards_box(m(0, 7), m(0, 8), m(0, 9)), field, lp);
  d.set_clock(static_cast<std::uint64_t>(counters[1]), m(0, 5));
  d.state().f = a.matrix(key + ".f", 3, n);
  d.restore_step_control(static_cast<std::uint64_t>(counters[2]), m(0, 6));
  return d;
}

}  // namespace edwards
