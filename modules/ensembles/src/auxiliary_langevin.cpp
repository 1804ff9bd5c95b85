#include "edwards/ensembles/auxiliary_langevin.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "edwards/dynamics/langevin_substeps.hpp"

namespace edwards {

namespace {
void require(bool ok, std::string_view field, double value, std::string_view range) {
  if (!ok)
    throw std::invalid_argument("auxiliary_langevin: " + std::string(field) + " = " + std::to_string(value) +
                                " is out of range; accepted: " + std::string(range));
}
bool finite_positive(double v) { return v > 0.0 && std::isfinite(v); }
bool finite_non_negative(double v) { return v >= 0.0 && std::isfinite(v); }
}  // namespace

void auxiliary_langevin_parameters::validate() const {
  require(finite_positive(t_star), "T_star", t_star, "finite, > 0");
  require(finite_positive(t_aux), "T_aux", t_aux, "finite, > 0");
  require(finite_positive(dt), "dt", dt, "finite, > 0");
  require(finite_non_negative(gamma), "gamma", gamma, "finite, >= 0");
  require(finite_non_negative(dt_safety), "dt_safety", dt_safety, "finite, >= 0");
}

auxiliary_langevin::auxiliary_langevin(particle_state s, lees_edwards_box box, auxiliary_field field,
                                       auxiliary_langevin_parameters p)
    : state_(std::move(s)), box_(box), field_(std::move(field)), p_(p), rng_(p.seed) {
  p_.validate();
  if (state_.v.cols() != state_.n() || state_.f.cols() != state_.n() || state_.mass.size() != state_.n())
    throw std::invalid_argument("auxiliary_langevin: state arrays do not match the number of grains");
  box_.set_shear_rate(0.0);
  update_weights();
  compute_forces();
}

void auxiliary_langevin::update_weights() {
  const double theta = std::min(p_.t_star, p_.t_aux);
  // An exact map of Maxwell(theta_old) onto Maxwell(theta): the bath is never out of step.
  if (theta_ > 0.0 && theta != theta_) state_.v *= std::sqrt(theta / theta_);
  theta_ = theta;
  field_.set_weights(theta / p_.t_star, theta / p_.t_aux);
}

void auxiliary_langevin::combine_forces() {
  const double we = field_.energy_weight(), wb = field_.block_weight();
  state_.f.noalias() = we * field_.grain_forces() + wb * field_.block_forces();
}

void auxiliary_langevin::compute_forces() {
  state_.f.setZero();
  field_.accumulate(state_, box_, p_.dt, step_);
}

double auxiliary_langevin::next_dt() const {
  if (p_.dt_safety == 0.0) return p_.dt;
  const double omega2 = field_.curvature_bound();
  if (!(omega2 > 0.0)) return p_.dt;
  return std::min(p_.dt, p_.dt_safety / std::sqrt(omega2));
}

void auxiliary_langevin::step() {
  const double h = next_dt();
  if (h < p_.dt) ++clamped_;
  langevin::kick(state_, 0.5 * h);
  langevin::drift(state_, 0.5 * h);
  langevin::thermostat(state_, p_.gamma, theta_, h, rng_, step_);
  langevin::drift(state_, 0.5 * h);
  for (Eigen::Index i = 0; i < state_.n(); ++i) box_.wrap(state_.x.col(i), state_.v.col(i), state_.image.col(i));
  ++step_;
  time_ += h;
  last_dt_ = h;
  compute_forces();
  langevin::kick(state_, 0.5 * h);
}

void auxiliary_langevin::draw_velocities(std::uint64_t key) {
  langevin::maxwell_velocities(state_, theta_, rng_, key);
}

void auxiliary_langevin::set_parameter(std::string_view name, double value) {
  if (name == "T_star" || name == "T_aux") {
    require(finite_positive(value), name, value, "finite, > 0");
    (name == "T_star" ? p_.t_star : p_.t_aux) = value;
    update_weights();
    combine_forces();
  } else if (name == "dt") {
    require(finite_positive(value), name, value, "finite, > 0");
    p_.dt = value;
  } else if (name == "gamma") {
    require(finite_non_negative(value), name, value, "finite, >= 0");
    p_.gamma = value;
  } else if (name == "dt_safety") {
    require(finite_non_negative(value), name, value, "finite, >= 0");
    p_.dt_safety = value;
  } else {
    throw std::invalid_argument("auxiliary_langevin: unknown parameter '" + std::string(name) +
                                "' (settable: T_star, T_aux, dt, gamma, dt_safety)");
  }
}

double auxiliary_langevin::parameter(std::string_view name) const {
  if (name == "T_star") return p_.t_star;
  if (name == "T_aux") return p_.t_aux;
  if (name == "dt") return p_.dt;
  if (name == "gamma") return p_.gamma;
  if (name == "dt_safety") return p_.dt_safety;
  if (name == "theta") return theta_;
  if (name == "w_E") return field_.energy_weight();
  if (name == "w_B") return field_.block_weight();
  throw std::invalid_argument("auxiliary_langevin: unknown parameter '" + std::string(name) +
                              "' (known: T_star, T_aux, dt, gamma, dt_safety, theta, w_E, w_B)");
}

double auxiliary_langevin::kinetic_temperature() const {
  if (state_.n() == 0) return 0.0;
  double twice_kinetic = 0.0;
  for (Eigen::Index i = 0; i < state_.n(); ++i) twice_kinetic += state_.mass[i] * state_.v.col(i).squaredNorm();
  return twice_kinetic / (3.0 * static_cast<double>(state_.n()));
}

}  // namespace edwards
