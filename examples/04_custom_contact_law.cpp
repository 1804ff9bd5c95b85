// Example 04: write your own contact law.
//
// What it teaches
//  - The `contact_law` concept (edwards/contact/contact_law.hpp) is the whole interface between a
//    law and the pair loop: a `history` type (per-contact memory, here empty), a constant
//    `has_history`, and evaluate(contact_geometry, history&) -> contact_force. Anything that
//    models it plugs into pair_force_field<Law>, and from there into every dynamics, observable
//    and protocol, without touching the pair loop.
//  - A linear spring-dashpot, F = (k delta - gamma v_n) n, written from scratch; the same law
//    also comes out of the stock parts, granular_law<linear_normal, constant_damping,
//    frictionless> (edwards/contact/granular_law.hpp): write a whole law when the parts do not fit.
//  - A closed form to test a law against: for a linear spring-dashpot a head-on collision has the
//    coefficient of restitution e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = gamma / (2 sqrt(k m_eff)),
//    whatever the impact speed.
//
// What it checks (exit code 1 if not): the law models the concept (static_assert); the pair loop
// gives F = k delta - gamma v_n on two grains; the composed stock law gives the same force; a
// collision integrated by dem_dynamics rebounds with the closed-form e (within 1 %).
#include <cmath>
#include <cstdio>
#include <numbers>

#include <fmt/core.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"

using namespace edwards;

// The new law. n points from j to i, so F > 0 along n pushes i away from j; v_n < 0 while
// the grains approach, so the dashpot adds repulsion on the way in and attraction on the way out.
struct linear_spring_dashpot {
  double k = 1.0;      // normal stiffness: F = k delta
  double gamma = 0.0;  // dashpot: F = -gamma v_n
  struct history {};   // no memory between steps (a tangential spring would live here)
  static constexpr bool has_history = false;

  [[nodiscard]] contact_force evaluate(const contact_geometry& g, history& /*unused*/) const {
    const double elastic = k * g.delta;
    const double fn = elastic - gamma * g.v_n;
    return {fn * g.n, vec3::Zero(), 0.5 * k * g.delta * g.delta, elastic};
  }
};
static_assert(contact_law<linear_spring_dashpot>, "a linear spring-dashpot is a contact law");

namespace {

// Two equal grains (R = 1) on the x axis, gap `gap` (negative: overlap), approaching at v each.
particle_state two_grains(double gap, double v) {
  particle_state s;
  s.species_table = {species::sphere("grain", 1.0, 1.0)};
  s.resize({0, 0});
  s.x.col(0) = vec3(10.0 - 1.0 - 0.5 * gap, 10.0, 10.0);
  s.x.col(1) = vec3(10.0 + 1.0 + 0.5 * gap, 10.0, 10.0);
  s.v.col(0) = vec3(v, 0.0, 0.0);
  s.v.col(1) = vec3(-v, 0.0, 0.0);
  return s;
}

}  // namespace

int main() {
  const lees_edwards_box box(20.0);
  const double m = species::sphere("grain", 1.0, 1.0).mass, m_eff = 0.5 * m;
  const double k = 1.0, zeta = 0.2, gamma = 2.0 * zeta * std::sqrt(k * m_eff);
  const linear_spring_dashpot law{k, gamma};
  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };

  // 1. The force of one contact through the pair loop, and through the composed stock law.
  const double delta = 2e-3, v = 1e-3;
  auto s = two_grains(-delta, v);
  pair_force_field<linear_spring_dashpot> mine(law, 0.1);
  (void)mine.accumulate(s, box, 1e-3, 0);
  const double f_mine = -s.f(0, 0);  // grain 0 is pushed towards -x
  using stock_law = granular_law<linear_normal, constant_damping, frictionless>;
  auto s2 = two_grains(-delta, v);
  pair_force_field<stock_law> stock(stock_law{linear_normal{k}, constant_damping{gamma, 0.0}, {}}, 0.1);
  (void)stock.accumulate(s2, box, 1e-3, 0);
  const double expected = k * delta + gamma * 2.0 * v;  // v_n = -2v: approaching
  fmt::print("force at delta = {:.0e}, approach speed {:.0e}: {:.6e} (closed form {:.6e}, stock law {:.6e})\n",
             delta, 2 * v, f_mine, expected, -s2.f(0, 0));
  check(std::abs(f_mine - expected) < 1e-14, "pair loop force equals k delta - gamma v_n");
  check(std::abs(-s2.f(0, 0) - f_mine) < 1e-14, "granular_law<linear_normal, constant_damping, frictionless> agrees");

  // 2. A head-on collision, integrated by the same velocity-Verlet dem_dynamics as a packing.
  const double omega = std::sqrt(k / m_eff) * std::sqrt(1.0 - zeta * zeta);
  const double contact_time = std::numbers::pi / omega;
  const double dt = contact_time / 2000.0;
  dem_dynamics<pair_force_field<linear_spring_dashpot>> md(two_grains(1e-3, v), box,
                                                          pair_force_field<linear_spring_dashpot>(law, 0.1), dt);
  const double approach = 2.0 * v;
  while (md.time() < 1e-3 / approach + 1.5 * contact_time) md.step();
  const double rebound = md.state().v(0, 1) - md.state().v(0, 0);
  const double e = rebound / approach;
  const double e_exact = std::exp(-std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta));
  fmt::print("collision: zeta = {}, restitution {:.5f} (closed form {:.5f}), {} steps\n", zeta, e, e_exact,
             md.step_count());
  // 1 %: the contact starts and ends inside a step, an error of order dt / contact_time = 5e-4.
  check(std::abs(e / e_exact - 1.0) < 0.01, "restitution equals exp(-pi zeta / sqrt(1 - zeta^2))");
  check(md.totals().contacts == 0, "the grains have separated");

  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
