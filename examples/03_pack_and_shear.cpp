// Example 03: prepare a packing and shear it.
//
// What it teaches
//  - prepare_packing (edwards/protocols/packing.hpp): a random gas compressed with dissipation
//    and held by a pressure servo until it is a mechanically stable packing at the target
//    pressure (10 MPa for glass = 3.45e-4 G). Its report gives phi, pressure and coordination.
//  - with_contact_law turns the run-time contact_parameters (what the CLI and files carry) into
//    one compile-time law, and calls your code with it: everything inside is instantiated for
//    that law, with no virtual call per contact.
//  - make_sheared_dynamics (edwards/protocols/sheared_system.hpp): velocity-Verlet dem_dynamics
//    of the contacts plus a (here unused) perturbing force, in a Lees-Edwards cell sheared at
//    constant volume. The run starts from the linear profile v_y = rate (z - L/2).
//  - Observables read the state through an `observation` (observe(md)) and record series:
//    pressure_tensor gives the pressure trace/3 and the shear stress -sigma_yz, energy the
//    elastic energy.
//
// What it checks (exit code 1 if not): the packing converged and is jammed (z >= 6); the
// pressure at the start of the shear is the packing's; the packing resists the shear: the mean
// shear stress is positive (the boundaries do work, the damping dissipates it) and, for
// frictionless grains, well below the pressure (stress ratio < 0.5).
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

#include "edwards/observables/energy.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/series_tools.hpp"
#include "edwards/protocols/sheared_system.hpp"

using namespace edwards;

int main() {
  // 1. The packing: 64 grains of the paper's binary mixture at 10 MPa.
  packing_parameters pp;
  pp.grains = 64;
  pp.seed = 3;
  const packing pk = prepare_packing(pp);
  const auto& r = pk.report;
  fmt::print("packing: {} grains, phi = {:.4f}, pressure = {:.4e}, z = {:.2f} ({:.2f} without {} rattlers)\n",
             pk.state.size(), r.fraction, r.pressure, r.coordination, r.coordination_no_rattlers, r.rattlers);

  // 2. Shear: frictionless Hertz with the default viscoelastic damping, at the paper's rate.
  contact_parameters contact;  // mu = 0, damping viscoelastic, eta_n = 0.5
  const double rate = 1e-4, strain = 0.2;
  const double dt = choose_time_step(0.0, pk.state, pk.box, contact);  // t_c / 50
  observable_set obs;
  obs.add(pressure_tensor{});
  obs.add(energy{});
  with_contact_law(contact, [&](auto law) {
    lees_edwards_box box = pk.box;
    box.set_shear_rate(rate);
    auto md = make_sheared_dynamics(pk.state, box, law, dt);
    md.impose_streaming_profile();
    md.compute_forces();  // the damping forces depend on the velocities just set
    const auto steps = static_cast<std::uint64_t>(strain / (rate * dt));
    fmt::print("shearing for strain {} at rate {}: {} steps of dt = {:.4f}\n", strain, rate, steps, dt);
    obs.sample(observe(md));
    for (std::uint64_t k = 1; k <= steps; ++k) {
      md.step();
      if (k % 20 == 0) obs.sample(observe(md));
    }
    return 0;
  });

  // 3. Read the recorded series back. sigma_yz < 0 for v_y increasing with z: the shear stress
  //    the boundaries apply is -sigma_yz.
  const auto results = obs.result();
  const series& pt = find_series(results, "pressure_tensor");
  const series& en = find_series(results, "energy");
  const auto p_col = column_index(pt, "pressure"), yz_col = column_index(pt, "yz");
  fmt::print("{:>8} {:>12} {:>13} {:>12}\n", "strain", "pressure", "shear stress", "E elastic");
  for (Eigen::Index k = 0; k < pt.samples(); k += pt.samples() / 10)
    fmt::print("{:>8.3f} {:>12.4e} {:>13.4e} {:>12.4e}\n", rate * pt.time[static_cast<std::size_t>(k)],
               pt.values(k, p_col), -pt.values(k, yz_col), en.values(k, 0));
  const auto [pressure, pressure_sd] = column_mean(pt, p_col, 0.5);  // second half: past the elastic loading
  const double shear_stress = -column_mean(pt, yz_col, 0.5).first;
  fmt::print("second half: pressure {:.4e} (sd {:.1e}), shear stress {:.4e}, stress ratio {:.3f}\n", pressure,
             pressure_sd, shear_stress, shear_stress / pressure);

  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };
  // Jammed frictionless spheres are at least isostatic: z >= 2d = 6 once rattlers are removed.
  check(r.converged && r.coordination_no_rattlers >= 6.0, "the packing is jammed (isostatic or above)");
  // The imposed profile adds small viscous contact forces to the virial: a few per cent at most.
  check(std::abs(pt.values(0, p_col) / r.pressure - 1.0) < 0.05, "the shear starts at the packing's pressure");
  check(shear_stress > 0.0, "the packing resists the shear (positive mean shear stress)");
  check(shear_stress < 0.5 * pressure, "frictionless grains: stress ratio well below 1");
  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
