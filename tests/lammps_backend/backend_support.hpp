#pragma once
// Shared by the LAMMPS backend's tests: the oracle's 200-grain packing sheared to a large
// Lees-Edwards offset, the native engine set up the way tests/oracle bridges LAMMPS' conventions,
// the comparisons, and a small Einstein-relation experiment written once for any dynamics.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/core.h>

#include "edwards/analysis/fdt_analyzer.hpp"
#include "edwards/contact/contact_parameters.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/io/lammps_data.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/response.hpp"

namespace edwards::backend_test {

constexpr double dt = 0.02;  // the oracle's time step (t_c / 50 of this packing is larger)

inline io::loaded_packing fixture() {
  io::validation_options opt;
  opt.max_overlap_fraction = std::numeric_limits<double>::infinity();
  return io::read_lammps_data(std::string(ORACLE_DATA_DIR) + "/packing-200.data", 1.0, opt);
}

inline contact_parameters law(double mu, bool damped) {
  contact_parameters p;
  p.friction = mu;
  p.damping = damped ? "viscoelastic" : "none";
  return p;
}

// The fixture sheared quickly (rate 1e-2, viscous, frictionless) to `strain` natively, so that
// the offset is large and every contact real (as tests/oracle), then put on the linear profile
// of `rate` at rest otherwise.
inline io::loaded_packing sheared_start(double strain, double rate) {
  auto pk = fixture();
  if (strain > 0.0) {
    const double fast = 1e-2;
    with_contact_law(law(0.0, true), [&](auto l) {
      using field_t = pair_force_field<decltype(l)>;
      dem_dynamics<field_t> md(pk.state, lees_edwards_box(pk.box.length(), fast, 0.0), field_t(l, 0.2), dt);
      md.impose_streaming_profile();
      const auto steps = static_cast<long>(std::lround(strain / (fast * dt)));
      for (long k = 0; k < steps; ++k) md.step();
      pk.state = md.state();
      return 0;
    });
  }
  pk.box = lees_edwards_box(pk.box.length(), rate, strain);
  pk.state.w.setZero();
  pk.state.f.setZero();
  pk.state.torque.setZero();
  for (Eigen::Index i = 0; i < pk.state.n(); ++i)
    pk.state.v.col(i) = vec3(0.0, pk.box.streaming_velocity(pk.state.x(2, i)), 0.0);
  return pk;
}

// The scale of rounding in grain i's net force: the sum of the magnitudes of its Hertz contact
// forces (the net force of a grain in a packing may be nearly zero).
inline std::vector<double> force_scale(const particle_state& s, const lees_edwards_box& box) {
  const double k_n = contact_parameters{}.k_n();
  std::vector<double> sum(s.size(), 0.0);
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (Eigen::Index j = i + 1; j < s.n(); ++j) {
      const double d = box.minimum_image(vec3(s.x.col(i) - s.x.col(j))).norm();
      const double delta = s.radius[i] + s.radius[j] - d;
      if (delta <= 0.0) continue;
      const double r_eff = s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]);
      const double f = k_n * std::sqrt(r_eff) * std::pow(delta, 1.5);
      sum[static_cast<std::size_t>(i)] += f;
      sum[static_cast<std::size_t>(j)] += f;
    }
  return sum;
}

// max over grains of |a - b| / scale_i (grains with zero scale must agree exactly: else infinity).
inline double worst_relative(const coords& a, const coords& b, const std::vector<double>& scale) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const double d = (a.col(i) - b.col(i)).norm();
    const double sc = scale[static_cast<std::size_t>(i)];
    worst = std::max(worst, sc > 0.0 ? d / sc : (d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity()));
  }
  return worst;
}

// Positions equal modulo the lattice of `box`; returns max |dx| and max |dv|.
struct trajectory_gap {
  double x = 0.0, v = 0.0;
};
inline trajectory_gap gap(const particle_state& a, const particle_state& b, const lees_edwards_box& box) {
  trajectory_gap g;
  for (Eigen::Index i = 0; i < a.n(); ++i) {
    g.x = std::max(g.x, box.minimum_image(vec3(vec3(a.x.col(i)) - vec3(b.x.col(i)))).norm());
    g.v = std::max(g.v, (a.v.col(i) - b.v.col(i)).norm());
  }
  return g;
}

// The Einstein-relation experiment in its simplest sequential form, for any dynamics: after a
// transient, `origins` windows one after the other on one trajectory; in each, the origin is
// taken (MSD and response, signs of that origin), the force f eps_i along x acts for the window
// (`perturb(f, signs, step)`), and is then switched off (`unperturb()`) for `gap` steps so the
// next origin starts from a relaxed state. B and chi feed the fdt_analyzer unchanged.
struct fdt_plan {
  std::uint64_t transient = 0, window = 0, interval = 1, gap = 0;
  std::size_t origins = 4;
  double force = 1e-4;
  std::uint64_t seed = 1;
};

template <class D, class Perturb, class Unperturb, class Observe>
fdt_result sequential_fdt(D& d, const fdt_plan& p, Perturb perturb, Unperturb unperturb, Observe observe) {
  const std::size_t lags = static_cast<std::size_t>(p.window / p.interval) + 1;
  msd b(p.interval, lags);
  response chi(p.force, p.seed, p.interval, lags);
  for (std::uint64_t k = 0; k < p.transient; ++k) d.step();
  for (std::size_t o = 0; o < p.origins; ++o) {
    const auto at = observe(d);
    b.add_origin(at);
    const auto k = chi.add_origin(at);
    perturb(p.force, chi.signs(k), d.step_count());
    for (std::uint64_t s = 1; s <= p.window; ++s) {
      d.step();
      if (s % p.interval == 0) {
        const auto now = observe(d);
        b.sample(now);
        chi.sample(now);
      }
    }
    unperturb();
    for (std::uint64_t s = 0; s < p.gap; ++s) d.step();
  }
  // The series' times are already lags t - t_w (lag_table).
  return fdt_analyzer{}.analyze(fdt_data::from_series(b.per_origin_common(), chi.per_origin_common()));
}

}  // namespace edwards::backend_test
