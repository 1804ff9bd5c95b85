// The auxiliary-model Langevin sampler: its parameter contract, the rescaled formulation, loop-order
// independence of the noise, stability as T_aux -> 0 and annealing into a blocked configuration.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "edwards/ensembles/blocked_state.hpp"
#include "relaxed_packing.hpp"

using namespace edwards;

namespace {

bool all_finite(const particle_state& s) { return s.x.allFinite() && s.v.allFinite() && s.f.allFinite(); }

auxiliary_langevin_parameters params(double t_star, double t_aux, double dt, double gamma) {
  auxiliary_langevin_parameters p;
  p.t_star = t_star;
  p.t_aux = t_aux;
  p.dt = dt;
  p.gamma = gamma;
  return p;
}

}  // namespace

TEST_CASE("Parameters by name; bad names and values are refused") {
  auto p = testing::random_packing(12, 0.6, 1);
  auxiliary_langevin s(p.state, p.box, auxiliary_field(), params(1e-4, 1e-8, 0.05, 1.0));
  CHECK(s.parameter("T_star") == 1e-4);
  CHECK(s.parameter("T_aux") == 1e-8);
  s.set_parameter("dt", 0.02);
  s.set_parameter("gamma", 0.5);
  CHECK(s.parameter("dt") == 0.02);
  CHECK(s.parameter("gamma") == 0.5);
  CHECK_THROWS_AS(s.set_parameter("T_aux", 0.0), std::invalid_argument);
  CHECK_THROWS_AS(s.set_parameter("T_star", -1.0), std::invalid_argument);
  CHECK_THROWS_AS(s.set_parameter("dt", std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(s.set_parameter("gamma", -0.1), std::invalid_argument);
  CHECK_THROWS_AS(s.set_parameter("temperature", 1.0), std::invalid_argument);
  CHECK_THROWS_AS((void)s.parameter("temperature"), std::invalid_argument);
  CHECK_THROWS_AS(auxiliary_langevin(p.state, p.box, auxiliary_field(), params(1e-4, 1e-8, 0.0, 1.0)),
                  std::invalid_argument);
}

TEST_CASE("theta = min(T*, T_aux) with weights theta/T* and theta/T_aux, both at most 1") {
  auto p = testing::random_packing(12, 0.65, 2);
  auxiliary_langevin s(p.state, p.box, auxiliary_field(), params(1e-4, 1e-8, 0.05, 1.0));
  CHECK(s.sampling_temperature() == doctest::Approx(1e-8));
  CHECK(s.energy_weight() == doctest::Approx(1e-4));
  CHECK(s.block_weight() == doctest::Approx(1.0));
  s.set_parameter("T_aux", 1.0);  // now T* < T_aux: the potential E + (T*/T_aux) E_block at T*
  CHECK(s.sampling_temperature() == doctest::Approx(1e-4));
  CHECK(s.energy_weight() == doctest::Approx(1.0));
  CHECK(s.block_weight() == doctest::Approx(1e-4));
}

TEST_CASE("A change of temperatures rescales velocities exactly and recombines the forces") {
  auto p = testing::random_packing(20, 0.65, 3);
  auxiliary_langevin s(p.state, p.box, auxiliary_field(), params(1e-4, 1e-6, 0.05, 1.0));
  s.draw_velocities(7);
  const coords v0 = s.state().v;
  s.set_parameter("T_aux", 4e-8);  // theta 1e-6 -> 4e-8: velocities scale by 0.2
  CHECK((s.state().v - 0.2 * v0).cwiseAbs().maxCoeff() < 1e-15 * v0.cwiseAbs().maxCoeff());
  const coords recombined = s.state().f;
  s.compute_forces();
  CHECK((s.state().f - recombined).cwiseAbs().maxCoeff() < 1e-13 * recombined.cwiseAbs().maxCoeff());
}

TEST_CASE("The trajectory does not depend on the order of the grains") {
  // Noise is keyed by grain id, so a permuted copy follows the same trajectory up to round-off
  // (summation order), amplified over 50 steps by at most e^(omega t) ~ e^5.
  auto p = testing::random_packing(24, 0.66, 4, 0.3);
  auto q = p;
  std::vector<Eigen::Index> perm(24);
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  std::rotate(perm.begin(), perm.begin() + 5, perm.end());
  for (Eigen::Index k = 0; k < 24; ++k) {
    const auto from = perm[static_cast<std::size_t>(k)];
    q.state.type[static_cast<std::size_t>(k)] = p.state.type[static_cast<std::size_t>(from)];
    q.state.id[static_cast<std::size_t>(k)] = p.state.id[static_cast<std::size_t>(from)];
    q.state.x.col(k) = p.state.x.col(from);
  }
  q.state.refresh_per_grain();
  const auto par = params(1e-4, 1e-7, 0.1, 0.5);
  auxiliary_langevin a(p.state, p.box, auxiliary_field(), par), b(q.state, q.box, auxiliary_field(), par);
  a.draw_velocities(3);
  b.draw_velocities(3);
  for (int k = 0; k < 50; ++k) {
    a.step();
    b.step();
  }
  double worst = 0.0;
  for (Eigen::Index k = 0; k < 24; ++k)
    worst = std::max(worst, (b.state().x.col(k) - a.state().x.col(perm[static_cast<std::size_t>(k)])).norm());
  CHECK(worst < 1e-9);
  CHECK(a.step_count() == 50);
  // The heavily overlapping start shortens some steps (curvature bound); both copies alike.
  CHECK(a.time() <= 5.0 + 1e-12);
  CHECK(a.time() == doctest::Approx(b.time()).epsilon(1e-12));
  CHECK(a.clamped_steps() == b.clamped_steps());
}

TEST_CASE("Stable to T_aux = 1e-12 at a fixed step, where the textbook formulation is not") {
  // Paper path 3: T* held, T_aux lowered geometrically by 6 decades. The weights stay <= 1, so
  // the step dt = 0.1 (below the curvature bound of E + E_block) is never shortened.
  auto p = testing::relaxed_packing(16, 0.70, 2);
  auxiliary_langevin s(p.state, p.box, auxiliary_field(), params(1e-4, 1e-6, 0.1, 0.05));
  s.draw_velocities(1);
  for (int k = 0; k < 5000; ++k) s.step();
  const double hot = s.e_block();
  CHECK(s.field().unbalanced_fraction() == 1.0);  // molten: every grain out of balance
  const long steps = 40000;
  for (long k = 0; k < steps; ++k) {
    s.set_parameter("T_aux", 1e-6 * std::pow(1e-6, std::min(1.0, double(k) / (0.75 * double(steps)))));
    s.step();
    if (k % 1000 == 0) REQUIRE(all_finite(s.state()));  // NaN would persist: sparse checks suffice
  }
  REQUIRE(all_finite(s.state()));
  CHECK(s.parameter("T_aux") == doctest::Approx(1e-12));
  CHECK(s.clamped_steps() == 0);
  // E_block falls with T_aux ((3N/2) T_aux at equilibrium) until the anneal falls out of
  // equilibrium. With T* held it may end in a local minimum of E_block (next test); even then
  // most of it is gone (worst E_block/E_block_hot in a sweep of 12 packings: 0.11).
  CHECK(s.e_block() < 0.3 * hot);
  // The bath kept up: for 48 degrees of freedom Tkin/theta has a relative spread of 0.2.
  CHECK(s.kinetic_temperature() < 3.0 * s.sampling_temperature());
  // The textbook potential E + (T*/T_aux) E_block at T* has curvature bound w_B = 1e8 times larger:
  // dt = 0.1 would be far beyond Verlet's limit h omega < 2.
  const double textbook = s.field().curvature_bound(1.0, s.parameter("T_star") / s.parameter("T_aux"));
  CHECK(0.1 * std::sqrt(textbook) > 100.0);
}

TEST_CASE("Annealing T_aux and T* to 1e-12 ends in a blocked configuration") {
  // Both temperatures lowered geometrically (T* 1e-4 -> 1e-12, T_aux 1e-6 -> 1e-12), so the
  // weight w_E = T_aux/T* of E grows to 1 at the end. That matters: E_block alone has local
  // minima with F != 0 (F along a zero mode of the Hessian of E, so K F = 0); with T* held at
  // 1e-4 about one anneal in five ends in one. With w_E -> 1 the descent is that of
  // E + E_block, whose only attractors have F = 0: in a sweep of 24 packings (16 and 24 grains)
  // the worst max|F_a|/<f> was 3e-4. The floor set by T_aux = 1e-12 is sqrt(T_aux)/<f> ~ 1e-4,
  // so the bound 1e-3 says "blocked to within thermal noise".
  for (std::uint64_t seed : {3, 12}) {
    auto p = testing::relaxed_packing(16, 0.70, seed);
    auxiliary_langevin s(p.state, p.box, auxiliary_field(), params(1e-4, 1e-6, 0.1, 0.05));
    s.draw_velocities(1);
    for (int k = 0; k < 5000; ++k) s.step();
    const double hot = s.e_block();
    REQUIRE(s.field().max_force_ratio() > 0.03);
    const long steps = 50000, hold = 20000;
    for (long k = 0; k < steps + hold; ++k) {
      const double frac = std::min(1.0, double(k) / double(steps));
      s.set_parameter("T_aux", 1e-6 * std::pow(1e-6, frac));
      s.set_parameter("T_star", 1e-4 * std::pow(1e-8, frac));
      s.step();
    }
    REQUIRE(all_finite(s.state()));
    CHECK(s.field().max_force_ratio() < 1e-3);
    CHECK(s.field().unbalanced_fraction() == 0.0);
    // Down to its thermal floor: near a blocked state U = E + E_block is quadratic, so
    // <E_block> <= (3N/2) T_aux; a factor 5 covers the fluctuations of a 48-mode sum.
    CHECK(s.e_block() < 5.0 * 1.5 * 16 * s.parameter("T_aux"));
    CHECK(s.e_block() < 1e-5 * hot);
    CHECK(s.field().contacts().size() > 3 * 16);  // still jammed: blocked with contacts, not unjammed
    const auto report = report_blocked_state(s.field());
    CHECK(report.blocked());
    CHECK(report.mean_coordination_without_rattlers >= 6.0);  // frictionless: at least isostatic
  }
}

TEST_CASE("Restart from (state, box, parameters, clock) continues bit for bit") {
  // No hidden state: the noise is a function of (seed, step, id) and the contact sums run in
  // (i, j) order whatever the neighbour list's build history.
  auto p = testing::relaxed_packing(20, 0.68, 6, 0.3, 2000);
  const auto par = params(1e-4, 1e-7, 0.1, 0.3);
  auxiliary_langevin a(p.state, p.box, auxiliary_field(), par);
  a.draw_velocities(5);
  for (int k = 0; k < 100; ++k) a.step();
  auxiliary_langevin b(a.state(), a.box(), auxiliary_field(), a.parameters());
  b.set_clock(a.step_count(), a.time());
  for (int k = 0; k < 100; ++k) {
    a.step();
    b.step();
  }
  CHECK(a.state().x == b.state().x);
  CHECK(a.state().v == b.state().v);
  CHECK(a.time() == b.time());
}
