// LAMMPS as an oracle: the same 200-grain packing, read by both codes from one LAMMPS data file,
// must give the same contact forces as `pair_style granular` (hertz/material + mindlin, damping
// off) and the same trajectory under Lees-Edwards shear. The conventions that differ, and how
// each is bridged here, are in docs/lammps.md.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/io/lammps_data.hpp"
#include "lammps_oracle.hpp"

using namespace edwards;

namespace {

const std::string deck = std::string(ORACLE_SOURCE_DIR) + "/decks/oracle.in";
const std::string fixture = std::string(ORACLE_SOURCE_DIR) + "/data/packing-200.data";
const std::string work = ORACLE_WORK_DIR;

constexpr double rate = 1e-4;
constexpr double dt = 0.02;

// Sheared packings overlap across the z faces when the offset is changed by hand: let them.
io::loaded_packing read(const std::string& path) {
  io::validation_options opt;
  opt.max_overlap_fraction = std::numeric_limits<double>::infinity();
  return io::read_lammps_data(path, 1.0, opt);
}

contact_parameters elastic(double mu) {
  contact_parameters p;
  p.friction = mu;
  p.damping = "none";
  return p;
}

// The scale of rounding in grain i's net force: the sum of the magnitudes of its Hertz contact
// forces (its net force may be nearly zero in a packing at rest), computed here independently.
std::vector<double> force_scale(const particle_state& s, const lees_edwards_box& box) {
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

struct agreement {
  double worst = 0.0;  // max over grains of |ours - lammps| / scale
  double worst_plain = 0.0;  // max over grains of |ours - lammps| / max(|lammps|, tiny)
};

template <class Get>
agreement compare(const particle_state& s, const std::map<std::int64_t, oracle::grain_record>& lmp,
                  const coords& ours, const std::vector<double>& scale, Get get) {
  agreement a;
  REQUIRE(lmp.size() == s.size());
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto it = lmp.find(s.id[static_cast<std::size_t>(i)]);
    REQUIRE(it != lmp.end());
    const vec3 theirs = get(it->second);
    const double diff = (vec3(ours.col(i)) - theirs).norm();
    const double sc = scale[static_cast<std::size_t>(i)];
    if (sc > 0.0) a.worst = std::max(a.worst, diff / sc);
    else CHECK(diff == 0.0);
    a.worst_plain = std::max(a.worst_plain, diff / std::max(theirs.norm(), 1e-300));
  }
  return a;
}

// The fixture sheared quickly (rate 1e-2, viscous damping, frictionless) to `strain`, so that the
// Lees-Edwards offset strain * L is large but every contact is a real one (shifting the offset by
// hand would stack grains onto each other across the z faces).
particle_state sheared(const io::loaded_packing& pk, double strain) {
  if (strain == 0.0) return pk.state;
  const double fast = 1e-2;
  contact_parameters p;
  p.damping = "viscoelastic";
  return with_contact_law(p, [&](auto law) {
    using field_t = pair_force_field<decltype(law)>;
    dem_dynamics<field_t> md(pk.state, lees_edwards_box(pk.box.length(), fast, 0.0), field_t(law, 0.2), dt);
    md.impose_streaming_profile();
    const auto steps = static_cast<long>(std::lround(strain / (fast * dt)));
    for (long k = 0; k < steps; ++k) md.step();
    return md.state();
  });
}

// That packing on the linear profile of the test's shear rate, with (if spin > 0) random angular
// velocities of that size: written for LAMMPS, and read back from the same file for us.
io::loaded_packing shear_start(double strain, double spin, const std::string& path) {
  std::filesystem::create_directories(work);
  const auto pk = read(fixture);
  particle_state s = sheared(pk, strain);
  const lees_edwards_box box(pk.box.length(), rate, strain);
  s.w.setZero();
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    s.v.col(i) = vec3(0.0, box.streaming_velocity(s.x(2, i)), 0.0);
    if (spin > 0.0) {
      const auto u = counter_rng(7).uniform4(0, static_cast<std::uint64_t>(i), rng_stream::velocities);
      for (int k = 0; k < 3; ++k) s.w(k, i) = spin * (2.0 * u.u[k] - 1.0);
    }
  }
  io::write_lammps_data(path, s, box, "edwards oracle start");
  auto back = read(path);
  back.box.set_shear_rate(rate);
  return back;
}

}  // namespace

TEST_CASE("contact forces at step 0 agree with LAMMPS pair_style granular, with a Lees-Edwards offset") {
  if (!oracle::lmp_available()) {
    MESSAGE("lmp not on PATH: LAMMPS oracle skipped (scripts/setup.sh installs it)");
    return;
  }
  const auto start = shear_start(0.3, 0.0, work + "/offset.data");
  const auto& s0 = start.state;
  const auto scale = force_scale(s0, start.box);
  for (const double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    const auto lmp = oracle::run_oracle(deck, work + "/offset.data", mu, rate, 0, work + fmt::format("/step0-mu{}", mu));
    particle_state s = s0;
    with_contact_law(elastic(mu), [&](auto law) {
      pair_force_field<decltype(law)> field(law, 0.2);
      s.f.setZero();
      s.torque.setZero();
      // LAMMPS' setup force call does not advance the tangential history (historyupdate = 0),
      // so its step-0 forces are those of an evaluation with dt = 0 here.
      field.accumulate(s, start.box, 0.0, 0);
      return 0;
    });
    const auto f = compare(s, lmp, s.f, scale, [](const auto& r) { return r.f; });
    MESSAGE(fmt::format("mu = {}: max |dF| / sum |F_contact| = {:.2e}, max |dF| / |F| = {:.2e}", mu, f.worst,
                        f.worst_plain));
    // Rounding only: a few ulps of each contact force.
    CHECK(f.worst < 1e-10);
    // No history yet and no damping: no tangential force, no torque, in both codes.
    for (const auto& [id, r] : lmp) CHECK(r.torque.norm() == 0.0);
    CHECK(s.torque.norm() == 0.0);
  }
}

TEST_CASE("forces and torques after one frictional step agree with LAMMPS (torque arm R - delta/2 there)") {
  if (!oracle::lmp_available()) {
    MESSAGE("lmp not on PATH: LAMMPS oracle skipped");
    return;
  }
  const double mu = 0.3;
  const double strain0 = 0.3;
  const auto start = shear_start(strain0, 1e-3, work + "/spin.data");
  const auto lmp = oracle::run_oracle(deck, work + "/spin.data", mu, rate, 1, work + "/step1");
  {
    // The law with_contact_law(elastic(mu), ...) would pick, named so its history is visible.
    using law_t = granular_law<hertz_normal, no_damping, mindlin_coulomb>;
    const law_t law{hertz_normal::from_material(1.0, 0.2), {}, mindlin_coulomb::from_material(1.0, 0.2, mu)};
    using field_t = pair_force_field<law_t>;
    dem_dynamics<field_t> md(start.state, start.box, field_t(law, 0.2), dt);
    // Reproduce LAMMPS' setup: no history increment at step 0 ...
    for (auto& h : md.field().histories()) h = {};
    md.state().f.setZero();
    md.state().torque.setZero();
    md.field().accumulate(md.state(), md.box(), 0.0, 0);
    // ... and fix deform's timing: the tilt is updated at the end of a step, so the force of
    // step n sees the strain of step n - 1; here the box advances before the force.
    md.box().set_strain(strain0 - rate * dt);
    md.step();
    const auto& s = md.state();
    const auto scale = force_scale(s, md.box());
    const auto f = compare(s, lmp, s.f, scale, [](const auto& r) { return r.f; });
    MESSAGE(fmt::format("step 1, mu = 0.3: max |dF| / sum |F_contact| = {:.2e}", f.worst));
    CHECK(f.worst < 1e-10);

    // The torques LAMMPS would give with our contact forces: tau_i = -(R_i - delta/2) n x F_t
    // instead of -R_i n x F_t, i.e. ours plus (delta/2) n x F_t on both grains. F_t = -K_t a xi
    // with damping off (also after a Coulomb slip, which resets xi to match the capped force).
    coords expected = s.torque;
    std::vector<double> tscale(s.size(), 0.0);
    const auto& list = md.field().list();
    const double k_t = elastic(mu).k_t();
    for (Eigen::Index i = 0; i < s.n(); ++i)
      for (auto k = list.begin(i); k < list.begin(i + 1); ++k) {
        const auto j = static_cast<Eigen::Index>(list.neighbors()[static_cast<std::size_t>(k)]);
        const vec3 r = md.box().minimum_image(vec3(s.x.col(i) - s.x.col(j)));
        const double d = r.norm();
        const double delta = s.radius[i] + s.radius[j] - d;
        if (delta <= 0.0) continue;
        const vec3 n = r / d;
        const double a = std::sqrt(s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]) * delta);
        const vec3 ft = -k_t * a * md.field().histories()[static_cast<std::size_t>(k)].xi;
        const vec3 corr = 0.5 * delta * n.cross(ft);
        expected.col(i) += corr;
        expected.col(j) += corr;
        tscale[static_cast<std::size_t>(i)] += s.radius[i] * ft.norm();
        tscale[static_cast<std::size_t>(j)] += s.radius[j] * ft.norm();
      }
    const auto t = compare(s, lmp, expected, tscale, [](const auto& r) { return r.torque; });
    const auto raw = compare(s, lmp, s.torque, tscale, [](const auto& r) { return r.torque; });
    MESSAGE(fmt::format("step 1 torques: max |dtau| / sum R|F_t| = {:.2e} with the arm R - delta/2, {:.2e} "
                        "without (the convention difference)",
                        t.worst, raw.worst));
    CHECK(t.worst < 1e-10);
  }
}

TEST_CASE("frictionless elastic shear: positions after 1000 steps agree with LAMMPS") {
  if (!oracle::lmp_available()) {
    MESSAGE("lmp not on PATH: LAMMPS oracle skipped");
    return;
  }
  const long steps = 1000;
  const auto start = shear_start(0.0, 0.0, work + "/shear.data");
  const auto lmp = oracle::run_oracle(deck, work + "/shear.data", 0.0, rate, steps, work + "/shear");
  with_contact_law(elastic(0.0), [&](auto law) {
    using field_t = pair_force_field<decltype(law)>;
    dem_dynamics<field_t> md(start.state, start.box, field_t(law, 0.2), dt);
    md.box().set_strain(start.box.strain() - rate * dt);  // fix deform's timing, as above
    for (long k = 0; k < steps; ++k) md.step();
    const auto& s = md.state();
    double worst_x = 0.0, worst_v = 0.0, vscale = 0.0;
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const auto& r = lmp.at(s.id[static_cast<std::size_t>(i)]);
      // Equal modulo the lattice of the current box: LAMMPS keeps grains in its tilted cell.
      worst_x = std::max(worst_x, md.box().minimum_image(vec3(vec3(s.x.col(i)) - r.x)).norm());
      worst_v = std::max(worst_v, (vec3(s.v.col(i)) - r.v).norm());
      vscale = std::max(vscale, r.v.norm());
    }
    MESSAGE(fmt::format("after {} steps: max |dx| = {:.2e}, max |dv| = {:.2e} (max |v| = {:.2e})", steps, worst_x,
                        worst_v, vscale));
    CHECK(worst_x < 1e-8);
    // Velocities to the same relative accuracy, on their scale: the velocity jump rate L.
    CHECK(worst_v < 1e-8 * md.box().velocity_jump());
    return 0;
  });
}
