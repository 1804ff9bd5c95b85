// langevin_dynamics: its contract (concepts, parameters by name, refusals, frozen box), the
// counter-based noise (twins and permuted copies see the same noise), and closed forms of BAOAB
// for free grains (exact Maxwell velocities, velocity autocorrelation, drift under a force).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "calibration_run.hpp"
#include "edwards/dynamics/langevin_dynamics.hpp"
#include "edwards/observables/unwrap.hpp"

using namespace edwards;

namespace {

using free_field = composite_field<perturbation_force>;  // no contacts: free grains
using free_dynamics = langevin_dynamics<free_field>;

static_assert(dynamics<testing::calibration_dynamics>);
static_assert(parametrized<testing::calibration_dynamics>);
static_assert(dynamics<free_dynamics>);

langevin_parameters params(double t, double gamma, double dt, std::uint64_t seed = 1) {
  langevin_parameters p;
  p.temperature = t;
  p.gamma = gamma;
  p.dt = dt;
  p.seed = seed;
  return p;
}

particle_state free_grains(int n) {
  particle_state s;
  s.species_table = paper_species();
  std::vector<int> types(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) types[static_cast<std::size_t>(i)] = i % 2;
  s.resize(types);
  for (Eigen::Index i = 0; i < s.n(); ++i) s.x.col(i) = vec3(0.5, 0.5, 0.5) * static_cast<double>(i % 7);
  return s;
}

testing::calibration_dynamics liquid(int n, std::uint64_t seed, const langevin_parameters& p) {
  lees_edwards_box box;
  auto s = testing::calibration_grains(n, 0.5, seed, box);
  const testing::calibration_law law{hertz_normal::from_material(1.0, 0.2), {}, {}};
  return {s, box, testing::calibration_field{{pair_force_field<testing::calibration_law>(law, 0.8), {}}}, p};
}

std::string message_of(const auto& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Parameters T, gamma, dt by name; bad names and values are refused naming the field") {
  auto md = liquid(16, 1, params(1e-2, 0.5, 0.05));
  CHECK(md.parameter("T") == 1e-2);
  CHECK(md.parameter("gamma") == 0.5);
  CHECK(md.parameter("dt") == 0.05);
  md.set_parameter("T", 2e-2);
  md.set_parameter("gamma", 0.0);
  md.set_parameter("dt", 0.02);
  CHECK(md.temperature() == 2e-2);
  CHECK(md.gamma() == 0.0);
  CHECK(md.dt() == 0.02);
  CHECK(message_of([&] { md.set_parameter("T", -1.0); }).find("temperature = -1") != std::string::npos);
  CHECK(message_of([&] { md.set_parameter("gamma", std::nan("")); }).find("gamma") != std::string::npos);
  CHECK(message_of([&] { md.set_parameter("dt", 0.0); }).find("dt = 0") != std::string::npos);
  CHECK(message_of([&] { md.set_parameter("shear_rate", 1.0); }).find("accepted: T, gamma, dt") != std::string::npos);
  CHECK_THROWS_AS((void)md.parameter("theta"), std::invalid_argument);
  CHECK(md.dt() == 0.02);  // a refused value changes nothing
  CHECK(message_of([] { (void)liquid(16, 1, params(1e-2, -0.1, 0.05)); }).find("gamma = -0.1") != std::string::npos);
}

TEST_CASE("The box is frozen: no shear, an existing offset kept") {
  auto s = free_grains(8);
  free_dynamics md(s, lees_edwards_box(10.0, 1e-2, 0.3), free_field{}, params(1e-2, 1.0, 0.1));
  for (int k = 0; k < 100; ++k) md.step();
  CHECK(md.box().shear_rate() == 0.0);
  CHECK(md.box().strain() == 0.3);
  CHECK(md.step_count() == 100);
  CHECK(md.time() == doctest::Approx(10.0));
}

TEST_CASE("Twins: a copy sees the same noise and follows the same trajectory bit for bit") {
  auto md = liquid(32, 2, params(1e-2, 0.3, 0.1));
  md.draw_velocities(3);
  for (int k = 0; k < 50; ++k) md.step();
  auto twin = md;
  for (int k = 0; k < 200; ++k) {
    md.step();
    twin.step();
  }
  CHECK(md.state().x == twin.state().x);
  CHECK(md.state().v == twin.state().v);
  // A different seed is a different bath.
  langevin_parameters other = md.parameters();
  other.seed = 99;
  testing::calibration_dynamics third(md.state(), md.box(), md.field(), other);
  auto fourth = md;
  third.set_clock(md.step_count(), md.time());
  third.step();
  fourth.step();
  CHECK(third.state().v != fourth.state().v);
}

TEST_CASE("The noise does not depend on the storage order of the grains") {
  // Keyed by grain id: a permuted copy follows the same trajectory up to round-off of the
  // (reordered) contact sums, amplified over 20 steps (t = 2) by far less than 1e6.
  auto md = liquid(24, 4, params(1e-2, 0.3, 0.1));
  md.draw_velocities(5);
  for (int k = 0; k < 100; ++k) md.step();
  particle_state p = md.state();
  std::vector<Eigen::Index> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  particle_state q = p;
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const auto from = perm[k];
    const auto to = static_cast<Eigen::Index>(k);
    q.type[k] = p.type[static_cast<std::size_t>(from)];
    q.id[k] = p.id[static_cast<std::size_t>(from)];
    q.x.col(to) = p.x.col(from);
    q.v.col(to) = p.v.col(from);
    q.image.col(to) = p.image.col(from);
  }
  q.refresh_per_grain();
  testing::calibration_dynamics permuted(q, md.box(), testing::calibration_field{{pair_force_field<testing::calibration_law>({hertz_normal::from_material(1.0, 0.2), {}, {}}, 0.8), {}}}, md.parameters());
  permuted.set_clock(md.step_count(), md.time());
  for (int k = 0; k < 20; ++k) {
    md.step();
    permuted.step();
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < perm.size(); ++k)
    worst = std::max(worst, (permuted.state().x.col(static_cast<Eigen::Index>(k)) - md.state().x.col(perm[k])).cwiseAbs().maxCoeff());
  CHECK(worst < 1e-9);
}

TEST_CASE("Free grains: Maxwell velocities at T per species, autocorrelation exp(-gamma t)") {
  // Without forces the B and A steps leave v alone and O is the exact Ornstein-Uhlenbeck update,
  // so the sampled velocities are exactly Maxwellian at T with <v(t) v(0)> = (T/m) exp(-gamma t).
  // 400 grains x 3 components x 300 samples, every 10 steps (correlation e^-1 between samples):
  // relative error of m <v^2> / T about 0.6 %; tolerance 3 % (5 sigma).
  const double t = 2e-3, gamma = 1.0, dt = 0.1;
  free_dynamics md(free_grains(400), lees_edwards_box(20.0), free_field{}, params(t, gamma, dt, 7));
  md.draw_velocities(1);
  std::vector<double> mv2(2, 0.0), corr(2, 0.0), count(2, 0.0);
  for (int sample = 0; sample < 300; ++sample) {
    const coords v0 = md.state().v;
    for (int k = 0; k < 10; ++k) md.step();
    for (Eigen::Index i = 0; i < md.state().n(); ++i) {
      const auto sp = static_cast<std::size_t>(md.state().type[static_cast<std::size_t>(i)]);
      mv2[sp] += md.state().mass[i] * md.state().v.col(i).squaredNorm() / 3.0;
      corr[sp] += md.state().mass[i] * md.state().v.col(i).dot(v0.col(i)) / 3.0;
      count[sp] += 1.0;
    }
  }
  for (std::size_t sp = 0; sp < 2; ++sp) {
    CHECK(mv2[sp] / count[sp] / t == doctest::Approx(1.0).epsilon(0.03));
    // exp(-gamma * 10 dt) = e^-1 = 0.368, error ~0.01 on the same samples.
    CHECK(corr[sp] / count[sp] / t == doctest::Approx(std::exp(-gamma * 10.0 * dt)).epsilon(0.1));
  }
}

TEST_CASE("Free grains under f eps_i: the twin difference is noise-free and drifts at (h f / 2m) coth(gamma h / 2)") {
  // The difference of two runs with the same noise obeys the noiseless BAOAB recursion, whose
  // steady drift is (h f / 2 m) (1 + c) / (1 - c), c = exp(-gamma h): the discrete mobility,
  // -> f / (m gamma) as h -> 0. Exact up to round-off.
  const double t = 1e-2, gamma = 0.5, h = 0.2, f = 1e-3;
  auto s = free_grains(6);
  free_dynamics md(s, lees_edwards_box(20.0), free_field{}, params(t, gamma, h, 3));
  md.draw_velocities(2);
  for (int k = 0; k < 10; ++k) md.step();
  auto forced = md;
  const std::vector<double> eps = {1, -1, -1, 1, 1, -1};  // net force zero
  std::get<0>(forced.field().fields).set(f, 0, eps, forced.step_count());
  forced.compute_forces();
  const int settle = 200, more = 100;  // gamma t = 20: transient e^-20
  for (int k = 0; k < settle; ++k) md.step(), forced.step();
  const Eigen::ArrayXd d1 = unwrapped_coordinate(forced.state(), forced.box(), 0) - unwrapped_coordinate(md.state(), md.box(), 0);
  for (int k = 0; k < more; ++k) md.step(), forced.step();
  const Eigen::ArrayXd d2 = unwrapped_coordinate(forced.state(), forced.box(), 0) - unwrapped_coordinate(md.state(), md.box(), 0);
  const double c = std::exp(-gamma * h);
  for (Eigen::Index i = 0; i < md.state().n(); ++i) {
    const double drift = h * f / (2.0 * md.state().mass[i]) * (1.0 + c) / (1.0 - c);
    CHECK((d2[i] - d1[i]) / (more * h) == doctest::Approx(eps[static_cast<std::size_t>(i)] * drift).epsilon(1e-8));
    // y and z: no force, identical noise, identical motion.
    CHECK(forced.state().x(1, i) == md.state().x(1, i));
  }
}
