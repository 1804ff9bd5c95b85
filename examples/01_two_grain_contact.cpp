// Example 01: two grains in contact, Hertz + Mindlin + Coulomb.
//
// What it teaches
//  - How a contact law is put together at compile time: granular_law<Normal, Damping, Tangential>
//    with hertz_normal, a damping model and mindlin_coulomb (edwards/contact/granular_law.hpp).
//  - That the pair loop, pair_force_field<Law>, is the only code that turns positions and
//    velocities into forces: the same object serves two grains here and 200 in a packing.
//  - The closed forms the law obeys:
//      normal      F_n = K_n sqrt(R_eff) delta^(3/2),  K_n = 4G / (3 (1 - nu))
//      energy      U_n = (2/5) K_n sqrt(R_eff) delta^(5/2)
//      tangential  F_t = K_t a s while K_t a s < mu F_n (a = sqrt(R_eff delta), K_t = 4G / (2 - nu)),
//                  then F_t = mu F_n: the grains slide (Coulomb).
//
// What it checks (exit code 1 if not): the pair loop's force and energy equal the closed forms
// to round-off (of the overlap); the forces on the two grains are opposite (Newton's third law); the tangential
// force follows the Mindlin spring and then saturates at mu F_n.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"

using namespace edwards;

int main() {
  const double shear_modulus = 1.0, poisson = 0.2, mu = 0.3;  // glass in reduced units (G = 1)
  const double r0 = 1.0, r1 = 0.075 / 0.105;                  // the paper's two radii
  const double k_n = 4.0 * shear_modulus / (3.0 * (1.0 - poisson));
  const double k_t = 4.0 * shear_modulus / (2.0 - poisson);
  const double r_eff = r0 * r1 / (r0 + r1);

  // No damping, so the force is purely elastic and the closed forms are exact.
  using law_t = granular_law<hertz_normal, no_damping, mindlin_coulomb>;
  const law_t law{hertz_normal::from_material(shear_modulus, poisson), {},
                  mindlin_coulomb::from_material(shear_modulus, poisson, mu)};

  // Two grains along x in a box much larger than they are (periodic, but they see no images).
  particle_state s;
  s.species_table = {species::sphere("large", r0, 1.0), species::sphere("small", r1, 1.0)};
  s.resize({0, 1});
  const lees_edwards_box box(20.0);
  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };

  // 1. Normal force against overlap: F_n grows as delta^(3/2), not linearly.
  fmt::print("Hertz normal force (G = 1, nu = 0.2, R_eff = {:.4f})\n", r_eff);
  fmt::print("{:>10} {:>14} {:>14} {:>10} {:>14}\n", "delta", "F_n (loop)", "closed form", "rel. err", "energy");
  for (const double delta : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2}) {
    pair_force_field<law_t> field(law, 0.1);
    s.x.col(0) = vec3(10.0, 10.0, 10.0);
    s.x.col(1) = vec3(10.0 + r0 + r1 - delta, 10.0, 10.0);
    s.f.setZero();
    s.torque.setZero();
    const force_totals t = field.accumulate(s, box, 1e-3, 0);
    const double fn = -s.f(0, 0);  // grain 1 is at +x, so grain 0 is pushed towards -x
    const double exact = k_n * std::sqrt(r_eff) * std::pow(delta, 1.5);
    const double u_exact = 0.4 * k_n * std::sqrt(r_eff) * std::pow(delta, 2.5);
    fmt::print("{:>10.1e} {:>14.6e} {:>14.6e} {:>10.1e} {:>14.6e}\n", delta, fn, exact, std::abs(fn / exact - 1),
               t.energy);
    // Positions near x = 10 carry an absolute rounding error ~1e-15, so the overlap, a difference
    // of such numbers, is known to ~1e-15 / delta relative: that is the tolerance.
    const double tolerance = 1e-14 / delta;
    check(std::abs(fn / exact - 1.0) < tolerance, "Hertz force equals K_n sqrt(R_eff) delta^(3/2)");
    check(std::abs(t.energy / u_exact - 1.0) < tolerance, "Hertz energy equals (2/5) K_n sqrt(R_eff) delta^(5/2)");
    check((s.f.col(0) + s.f.col(1)).norm() < 1e-15 * exact, "forces on the two grains are opposite");
  }

  // 2. Tangential force at fixed overlap. Grain 0 slides along y at speed v while the positions
  //    are held: each evaluation adds v dt to the contact's stored tangential displacement s
  //    (the Mindlin history), exactly as a step of the integrator would.
  const double delta = 3e-3, v = 1e-3, dt = 1e-2;  // s grows by 1e-5 per evaluation
  s.x.col(0) = vec3(10.0, 10.0, 10.0);
  s.x.col(1) = vec3(10.0 + r0 + r1 - delta, 10.0, 10.0);
  s.v.col(0) = vec3(0.0, v, 0.0);
  const double a = std::sqrt(r_eff * delta);
  const double fn = k_n * a * delta;
  fmt::print("\nMindlin tangential force at delta = {:.0e} (mu F_n = {:.4e})\n", delta, mu * fn);
  fmt::print("{:>12} {:>14} {:>14} {:>8}\n", "s", "|F_t| (loop)", "closed form", "state");
  pair_force_field<law_t> field(law, 0.1);
  for (int k = 1; k <= 200; ++k) {
    s.f.setZero();
    s.torque.setZero();
    (void)field.accumulate(s, box, dt, static_cast<std::uint64_t>(k));
    const double disp = v * dt * k;
    const double ft = std::abs(s.f(1, 0));
    const double exact = std::min(k_t * a * disp, mu * fn);
    if (k % 20 == 0)
      fmt::print("{:>12.4e} {:>14.6e} {:>14.6e} {:>8}\n", disp, ft, exact, k_t * a * disp < mu * fn ? "stick" : "slide");
    check(std::abs(ft - exact) <= 1e-9 * exact, "tangential force is min(K_t a s, mu F_n)");
    check(s.f(1, 0) * v < 0.0, "friction opposes the sliding");
  }
  // The tangential force also makes the grains spin: torques -R n x F_t, both of the same sign.
  check(s.torque(2, 0) * s.torque(2, 1) > 0.0, "both grains receive a torque of the same sign");

  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
