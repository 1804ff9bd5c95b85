// A downstream project: a new dynamics and a new observable written against edwards' concepts,
// outside the toolkit, built with find_package(edwards) (see CMakeLists.txt and README.md).
//
// The dynamics: athermal overdamped shear (Durian's bubble model for foams and emulsions, here
// with the toolkit's Hertz contacts). Grains have no inertia; each moves with the affine flow of
// the sheared cell plus its net contact force over a drag,
//     dx_i/dt = gammadot (z_i - L/2) e_y + F_i / (zeta m_i),
// integrated with explicit Euler while the Lees-Edwards box advances its offset. It models the
// `dynamics` concept (step, state, box, time, step_count), so every observable of the toolkit
// measures it as it measures the inertial DEM run; the force field is the toolkit's pair loop.
//
// The observable: the contact fabric, the mean over contacts of n n^T, whose yz component says
// how the contact network is oriented by the shear. In simple shear v_y = gammadot z the
// compressive axis is (e_y - e_z) / sqrt 2, so contacts gather along it and <n_y n_z> < 0.
//
// What it checks (exit 1 if not): the dynamics and the observable model the concepts
// (static_asserts); the box strained by gammadot t; in steady shear the fabric's yz component is
// negative and the shear stress (from the toolkit's pressure_tensor) opposes the flow; the file
// written holds the series sampled, read back through the toolkit's reader.
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/core.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/dynamics/dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/observable.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/series_tools.hpp"

using namespace edwards;

template <force_field Field>
class overdamped_shear {
 public:
  overdamped_shear(particle_state s, lees_edwards_box box, Field field, double drag, double dt)
      : state_(std::move(s)), box_(box), field_(std::move(field)), drag_(drag), dt_(dt) {
    compute_forces();
  }

  void step() {
    box_.advance(dt_);  // the offset the positions move into, before the forces see them
    for (Eigen::Index i = 0; i < state_.n(); ++i) {
      auto v = state_.v.col(i);
      v = state_.f.col(i) / (drag_ * state_.mass[i]);
      v.y() += box_.streaming_velocity(state_.x(2, i));
      state_.x.col(i) += dt_ * v;
      // Crossing a z face moves the grain to the image that streams with the other boundary.
      box_.wrap(state_.x.col(i), state_.v.col(i), state_.image.col(i));
    }
    ++step_;
    time_ += dt_;
    compute_forces();
  }

  [[nodiscard]] const particle_state& state() const { return state_; }
  [[nodiscard]] const lees_edwards_box& box() const { return box_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::uint64_t step_count() const { return step_; }
  [[nodiscard]] const force_totals& totals() const { return totals_; }
  [[nodiscard]] observation observe() const { return {state_, box_, &totals_, step_, time_}; }

 private:
  void compute_forces() {
    state_.f.setZero();
    state_.torque.setZero();
    totals_ = field_.accumulate(state_, box_, dt_, step_);
  }

  particle_state state_;
  lees_edwards_box box_;
  Field field_;
  double drag_, dt_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  force_totals totals_;
};

// Elastic frictionless Hertz: the drag is the only dissipation of overdamped motion.
using law_t = granular_law<hertz_normal, no_damping, frictionless>;
using shear_t = overdamped_shear<pair_force_field<law_t>>;
static_assert(dynamics<shear_t>, "overdamped_shear models edwards' dynamics concept");

class contact_fabric {
 public:
  void sample(const observation& obs) {
    const auto& s = obs.state;
    Eigen::Matrix3d fabric = Eigen::Matrix3d::Zero();
    const auto pairs = contact_pairs(s, obs.box);
    for (const auto& p : pairs) {
      const vec3 n = obs.box.minimum_image(vec3(s.x.col(p.i) - s.x.col(p.j))).normalized();
      fabric += n * n.transpose();
    }
    if (!pairs.empty()) fabric /= static_cast<double>(pairs.size());
    Eigen::RowVectorXd row(3);
    row << fabric(1, 2), fabric(1, 1) - fabric(2, 2), static_cast<double>(pairs.size());
    series_.append(static_cast<long long>(obs.step), obs.time, row);
  }
  void reset() { series_ = empty(); }
  [[nodiscard]] std::string name() const { return "contact_fabric"; }
  [[nodiscard]] std::vector<series> result() const { return {series_}; }

 private:
  static series empty() {
    return {"contact_fabric", "", "mean over contacts of n n^T: yz component, yy - zz, and the number of contacts",
            {"fabric_yz", "fabric_yy_minus_zz", "contacts"}, {}, {}, {}};
  }
  series series_ = empty();
};
static_assert(observable<contact_fabric>, "contact_fabric models edwards' observable concept");

int main() {
  packing_parameters pp;
  pp.grains = 64;
  pp.seed = 7;
  const packing pk = prepare_packing(pp);

  // Drag zeta = 1 per unit time. Explicit Euler is stable for dt < 2 zeta m / k; the time step
  // is a twentieth of the relaxation time zeta m / k of the stiffest contact of the packing
  // (k = dF/ddelta, Hertz), a margin for the overlaps, and so k, growing under shear (the
  // elastic energy rises about 50-fold by strain 0.2 at this rate).
  const law_t law{hertz_normal::from_material(1.0, 0.2), {}, {}};
  const double drag = 1.0, rate = 2e-3, strain = 0.4;
  const double delta_max = pk.report.max_overlap * pk.state.radius.minCoeff();  // reported relative to R_min
  const double stiffest = law.normal.evaluate(delta_max, 0.5 * pk.state.radius.maxCoeff()).stiffness;
  const double dt = 0.05 * drag * pk.state.mass.minCoeff() / stiffest;
  const auto steps = static_cast<std::uint64_t>(strain / (rate * dt));
  lees_edwards_box box = pk.box;
  box.set_shear_rate(rate);
  shear_t md(pk.state, box, pair_force_field<law_t>(law, 0.1), drag, dt);

  observable_set obs;
  obs.add(contact_fabric{});
  obs.add(pressure_tensor{});
  io::run_metadata meta;
  meta.subcommand = "downstream_overdamped_shear";
  meta.set("shear_rate", rate).set("dt", dt).set("drag", drag);
  const std::string path = "overdamped_shear.h5";
  io::trajectory_writer out(path, meta);
  out.append(md.state(), md.box(), md.step_count(), md.time());
  const std::uint64_t every = steps / 200 + 1;
  for (std::uint64_t k = 0; k < steps; ++k) {
    md.step();
    if (md.step_count() % every == 0) obs.sample(md.observe());
  }
  out.append(md.state(), md.box(), md.step_count(), md.time());
  for (const auto& s : obs.result()) out.write_series(s);
  out.close();

  // Steady state: the second half of the samples (strain 0.2 .. 0.4; the fabric and the stress
  // build up over a strain of about 0.1). Measured with seed 7: <n_y n_z> = -0.07,
  // P_yz / p = -0.44.
  const auto results = obs.result();
  const series& fabric = find_series(results, "contact_fabric");
  const series& stress = find_series(results, "pressure_tensor");
  const double fabric_yz = column_mean(fabric, column_index(fabric, "fabric_yz"), 0.5).first;
  const double p_yz = column_mean(stress, column_index(stress, "yz"), 0.5).first;
  const double pressure = column_mean(stress, column_index(stress, "pressure"), 0.5).first;
  fmt::print("{} grains, {} steps of dt = {:.3g} to strain {:.2f} at rate {:.1e}\n", md.state().size(), steps, dt,
             md.box().strain(), rate);
  fmt::print("steady shear: <n_y n_z> = {:.4f}, P_yz = {:.3e}, pressure = {:.3e} (friction P_yz / p = {:.3f})\n",
             fabric_yz, p_yz, pressure, p_yz / pressure);
  fmt::print("written {} ({} fabric samples)\n", path, fabric.samples());

  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };
  check(std::abs(md.box().strain() - rate * md.time()) < 1e-9, "the box strained by gammadot t");
  check(fabric_yz < 0.0, "contacts gather along the compressive axis: <n_y n_z> < 0");
  check(p_yz < 0.0, "the shear stress opposes the flow (P_yz < 0 with the toolkit's sign)");
  const series back = io::read_series(path, "contact_fabric");
  check(back.columns == fabric.columns && back.values == fabric.values, "the file holds the series sampled");
  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
