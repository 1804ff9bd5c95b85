// Example 06: write your own ensemble (a dynamics, or bath) and anneal it.
//
// What it teaches
//  - The `dynamics` concept (edwards/dynamics/dynamics.hpp): step(), state(), box(), time(),
//    step_count(). Add set_parameter/parameter by name (`parametrized`) and the generic
//    annealing_scheduler (edwards/analysis/annealing_scheduler.hpp) can drive it: it evaluates
//    each stage's schedules before every step and hands the values over by name.
//  - A new bath from scratch: overdamped (Brownian) dynamics of the grains in any force field,
//        dx = F / (gamma m) dt + sqrt(2 T dt / (gamma m)) xi       (Euler-Maruyama)
//    whose stationary distribution is exp(-U / T) whatever the mobilities.
//  - Schedules: a geometric ramp of T (equal time per decade), then a constant plateau, with a
//    trigger saying when to record.
//  - Measuring it with the same observables as the sheared run (energy, pressure_tensor), plus a
//    new one for an equilibrium bath: the configurational temperature
//        T_conf = < sum_i |grad_i U|^2 > / < sum_i laplacian_i U >,
//    which equals T in any equilibrium state exp(-U/T) (Rugh 1997) without looking at velocities.
//    For a pair potential u(d) the Laplacian is 2 (u'' + 2 u' / d) per contact; for Hertz
//    u' = -F_n and u'' = dF_n/ddelta.
//
// What it checks (exit code 1 if not): the dynamics models the concepts (static_asserts); after
// annealing a frictionless 64-grain packing from T = 1e-7 to 1e-9, T_conf on the plateau equals
// the bath's T within 5 % (measured over noise seeds: bias +1 % from the time step, scatter 1-2 %).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include <fmt/core.h>

#include "edwards/analysis/annealing_scheduler.hpp"
#include "edwards/contact/granular_law.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/series_tools.hpp"

using namespace edwards;

// The new bath. Velocities are not a degree of freedom of overdamped dynamics: they stay zero.
template <force_field Field>
class brownian_dynamics {
 public:
  brownian_dynamics(particle_state s, lees_edwards_box box, Field field, double temperature, double gamma, double dt,
                    std::uint64_t seed)
      : state_(std::move(s)), box_(box), field_(std::move(field)), T_(temperature), gamma_(gamma), dt_(dt), rng_(seed) {
    state_.v.setZero();
    compute_forces();
  }

  void step() {
    for (Eigen::Index i = 0; i < state_.n(); ++i) {
      const double mobility_dt = dt_ / (gamma_ * state_.mass[i]);
      // A stream number of its own, so this noise never repeats another consumer's.
      const auto z = rng_.normal4(step_, static_cast<std::uint64_t>(state_.id[static_cast<std::size_t>(i)]), 100);
      state_.x.col(i) += mobility_dt * state_.f.col(i) + std::sqrt(2.0 * T_ * mobility_dt) * vec3(z.z[0], z.z[1], z.z[2]);
      box_.wrap(state_.x.col(i), state_.v.col(i), state_.image.col(i));
    }
    ++step_;
    time_ += dt_;
    compute_forces();
  }
  void compute_forces() {
    state_.f.setZero();
    state_.torque.setZero();
    totals_ = field_.accumulate(state_, box_, dt_, step_);
  }

  // dynamics
  [[nodiscard]] const particle_state& state() const { return state_; }
  [[nodiscard]] const lees_edwards_box& box() const { return box_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  [[nodiscard]] const force_totals& totals() const { return totals_; }
  // parametrized: the scheduler sets T by name; anything else is refused, naming it.
  void set_parameter(std::string_view name, double value) {
    if (name != "T") throw std::invalid_argument(fmt::format("brownian_dynamics: unknown parameter '{}' (accepted: T)", name));
    if (!(value >= 0.0)) throw std::invalid_argument(fmt::format("brownian_dynamics: T = {} (accepted: >= 0)", value));
    T_ = value;
  }
  [[nodiscard]] double parameter(std::string_view name) const {
    if (name != "T") throw std::invalid_argument(fmt::format("brownian_dynamics: unknown parameter '{}' (accepted: T)", name));
    return T_;
  }

 private:
  particle_state state_;
  lees_edwards_box box_;
  Field field_;
  double T_, gamma_, dt_;
  counter_rng rng_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  force_totals totals_;
};

// Conservative frictionless Hertz: the only law for which exp(-U/T) is the stationary state.
using law_t = granular_law<hertz_normal, no_damping, frictionless>;
using bath_t = brownian_dynamics<pair_force_field<law_t>>;
static_assert(dynamics<bath_t> && parametrized<bath_t> && schedulable<bath_t>);

// T_conf, accumulated over the samples (a ratio of means, not a mean of ratios).
class configurational_temperature {
 public:
  explicit configurational_temperature(hertz_normal law) : law_(law) {}
  void sample(const observation& obs) {
    const auto& s = obs.state;
    gradient2_ += s.f.squaredNorm();  // f = -grad U: the field is conservative
    for (const auto& p : contact_pairs(s, obs.box)) {
      const double ri = s.radius[p.i], rj = s.radius[p.j];
      const double d = obs.box.minimum_image(vec3(s.x.col(p.i) - s.x.col(p.j))).norm();
      const auto nr = law_.evaluate(ri + rj - d, ri * rj / (ri + rj));
      laplacian_ += 2.0 * (nr.stiffness - 2.0 * nr.force / d);
    }
    ++samples_;
  }
  void reset() { *this = configurational_temperature{law_}; }
  [[nodiscard]] std::string name() const { return "configurational_temperature"; }
  [[nodiscard]] double value() const { return gradient2_ / laplacian_; }
  [[nodiscard]] std::vector<series> result() const {
    series s{"configurational_temperature", "energy", "<|grad U|^2> / <laplacian U>", {"T_conf"}, {}, {}, {}};
    s.append(samples_, 0.0, Eigen::RowVectorXd::Constant(1, value()));
    return {s};
  }

 private:
  hertz_normal law_;
  double gradient2_ = 0.0, laplacian_ = 0.0;
  long long samples_ = 0;
};
static_assert(observable<configurational_temperature>);

int main() {
  packing_parameters pp;
  pp.grains = 64;
  pp.seed = 11;
  const packing pk = prepare_packing(pp);
  const law_t law{hertz_normal::from_material(1.0, 0.2), {}, {}};

  // The time step trades the Euler-Maruyama bias of T_conf (it grows with dt: measured +1 % at
  // dt = 0.1, +3 % at 0.3) against the time the soft modes need to relax (at dt = 0.02 the same
  // number of steps leaves a scatter of +-3 % between noise seeds, at 0.1 +-1.5 %).
  const double T_hot = 1e-7, T_cold = 1e-9, gamma = 1.0, dt = 0.1;
  const std::uint64_t ramp = 20000, plateau = 20000;
  bath_t bath(pk.state, pk.box, pair_force_field<law_t>(law, 0.1), T_hot, gamma, dt, 42);

  observable_set obs;
  obs.add(energy{});
  obs.add(pressure_tensor{});
  auto& t_conf = obs.add(configurational_temperature{law.normal});
  auto sample = [&](const bath_t& d, const stage<bath_t>&, std::uint64_t) {
    obs.sample(observation{d.state(), d.box(), &d.totals(), d.step_count(), d.time()});
  };

  std::vector<stage<bath_t>> stages(2);
  stages[0].name = "anneal";
  stages[0].duration = ramp;
  stages[0].parameters.emplace("T", geometric_schedule(T_hot, T_cold, static_cast<double>(ramp)));
  stages[1].name = "plateau";
  stages[1].duration = plateau;
  stages[1].parameters.emplace("T", constant_schedule(T_cold));
  stages[1].record = after(plateau / 4) && periodic(10);  // skip a quarter to relax
  stages[1].on_record = sample;
  annealing_scheduler<bath_t> scheduler;
  const bool finished = scheduler.run(bath, stages);

  const auto results = obs.result();
  const series& en = find_series(results, "energy");
  const series& pt = find_series(results, "pressure_tensor");
  const double e_mean = column_mean(en, column_index(en, "E"), 0.0).first;
  const double p_mean = column_mean(pt, column_index(pt, "pressure"), 0.0).first;
  fmt::print("packing: {} grains, pressure {:.4e}; annealed T {:.0e} -> {:.0e} over {} steps\n", pk.state.size(),
             pk.report.pressure, T_hot, T_cold, ramp);
  fmt::print("plateau at T = {:.1e}: <E> = {:.5e}, <p> = {:.4e}, T_conf = {:.4e} (T_conf / T = {:.4f}), {} samples\n",
             T_cold, e_mean, p_mean, t_conf.value(), t_conf.value() / T_cold, en.samples());

  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };
  check(finished && bath.parameter("T") == T_cold, "the scheduler ran every stage and left T at the plateau");
  check(std::abs(t_conf.value() / T_cold - 1.0) < 0.05, "configurational temperature equals the bath's T");
  check(p_mean > 0.5 * pk.report.pressure, "the packing stayed jammed");
  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
