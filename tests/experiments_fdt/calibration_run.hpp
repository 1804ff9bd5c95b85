#pragma once
// The fluctuation-dissipation measurement of the sheared experiment, run on an equilibrium
// Langevin liquid of the same grains: same force field type (contacts + perturbation_force),
// same observables (msd, response with balanced signs), same analyzer. Shared by the calibration
// test and by anyone who wants to rerun it with other numbers.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "edwards/analysis/fdt_analyzer.hpp"
#include "edwards/contact/granular_law.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/langevin_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/observables/msd.hpp"
#include "edwards/observables/response.hpp"

namespace edwards::testing {

// Frictionless Hertz without contact damping: conservative, so the Langevin bath alone sets T.
using calibration_law = granular_law<hertz_normal, no_damping, frictionless>;
using calibration_field = composite_field<pair_force_field<calibration_law>, perturbation_force>;
using calibration_dynamics = langevin_dynamics<calibration_field>;

// The defaults are the calibration test's state (see test_fdt_calibration.cpp for why).
struct calibration_setup {
  int grains = 128;                  // 50/50 paper_species (radii 1 and 0.714)
  double fraction = 0.50;            // volume fraction: a dense liquid
  double temperature = 1e-2;         // T of the bath, units G R^3
  double gamma = 0.3;                // friction per unit mass, 1 / time
  double dt = 0.1;
  std::uint64_t equilibration_steps = 4000;
  std::size_t origins = 1500;
  std::uint64_t sample_interval = 10;
  std::size_t lags = 20;             // window = sample_interval * lags steps
  std::uint64_t origin_spacing = 0;  // steps between origins on the unperturbed run; 0 = window
  double force = 1e-4;               // f: f R_large / T = 0.01, deep in linear response
  double skin = 0.8;                 // neighbour-list skin: fast grains, fewer rebuilds
  std::uint64_t seed = 1;
  // The force along x and z at once, each axis with its own signs (fdt --axes xz): components
  // "<species>_x" and "<species>_z" instead of the species.
  bool both_axes = false;
};

struct calibration_outcome {
  fdt_data data;
  std::vector<double> kinetic_temperature;  // per species, m <v_x^2> over the unperturbed run
  double seconds = 0.0;      // wall clock
  double cpu_seconds = 0.0;  // this process
  std::uint64_t steps = 0;   // all steps, unperturbed and perturbed
};

// Random sequential addition of non-overlapping grains at fraction 0.25, then every length scaled
// down to `fraction` (overlaps are then relaxed by the equilibration run).
inline particle_state calibration_grains(int n, double fraction, std::uint64_t seed, lees_edwards_box& box) {
  particle_state s;
  s.species_table = paper_species();
  std::vector<int> types(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) types[static_cast<std::size_t>(i)] = i % 2;
  s.resize(types);
  const double volume = (4.0 / 3.0 * std::numbers::pi * s.radius.cube()).sum();
  const double phi0 = std::min(fraction, 0.25);
  const double l0 = std::cbrt(volume / phi0);
  const lees_edwards_box open(l0);
  const counter_rng rng(seed);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    bool placed = false;
    for (std::uint64_t attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const auto u = rng.uniform4(attempt, static_cast<std::uint64_t>(i), rng_stream::packing);
      const vec3 x(u.u[0] * l0, u.u[1] * l0, u.u[2] * l0);
      placed = true;
      for (Eigen::Index j = 0; j < i && placed; ++j) {
        const double sum = s.radius[i] + s.radius[j];
        placed = open.minimum_image(vec3(x - s.x.col(j))).squaredNorm() >= sum * sum;
      }
      if (placed) s.x.col(i) = x;
    }
    if (!placed) throw std::runtime_error("calibration_grains: could not place a grain");
  }
  const double scale = std::cbrt(phi0 / fraction);
  s.x *= scale;
  box = lees_edwards_box(l0 * scale);
  return s;
}

inline observation observe(const calibration_dynamics& md) {
  return observation{md.state(), md.box(), &md.totals(), md.step_count(), md.time()};
}

// Twin runs: at each origin t_w the unperturbed trajectory is copied; the copy (same state, same
// counter-based noise) runs one window with the force f eps_i along x (and z: both_axes). B_s comes from the
// unperturbed run, chi_s = <eps_i (x_i^pert - x_i^unpert)> / f from the difference of the two.
inline calibration_outcome run_calibration(const calibration_setup& c) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  lees_edwards_box box;
  particle_state s = calibration_grains(c.grains, c.fraction, c.seed, box);
  const calibration_law law{hertz_normal::from_material(1.0, 0.2), {}, {}};
  langevin_parameters p;
  p.temperature = c.temperature;
  p.gamma = c.gamma;
  p.dt = c.dt;
  p.seed = c.seed;
  calibration_dynamics md(s, box, calibration_field{{pair_force_field<calibration_law>(law, c.skin), {}}}, p);
  md.draw_velocities(c.seed);
  for (std::uint64_t k = 0; k < c.equilibration_steps; ++k) md.step();

  const std::uint64_t window = c.sample_interval * c.lags;
  const std::uint64_t spacing = c.origin_spacing ? c.origin_spacing : window;
  if (spacing % c.sample_interval != 0) throw std::invalid_argument("origin_spacing: not a multiple of sample_interval");
  // One msd and two responses per axis; the z signs from another seed, so the axes' are independent.
  struct axis_observables {
    int axis;
    msd b;
    response perturbed, unperturbed;  // the same seed: the same signs
  };
  std::vector<axis_observables> axes;
  for (const int a : c.both_axes ? std::vector<int>{0, 2} : std::vector<int>{0}) {
    const std::uint64_t seed = a == 0 ? c.seed : c.seed + 1000;
    axes.push_back({a, msd(c.sample_interval, c.lags + 1, a), response(c.force, seed, c.sample_interval, c.lags + 1, a),
                    response(c.force, seed, c.sample_interval, c.lags + 1, a)});
  }
  const std::size_t n_species = s.species_table.size();
  std::vector<double> mv2(n_species, 0.0), counts(n_species, 0.0);
  std::uint64_t steps = c.equilibration_steps;

  auto main_step = [&] {
    md.step();
    ++steps;
    if (md.step_count() % c.sample_interval != 0) return;
    const auto o = observe(md);
    for (auto& a : axes) {
      a.b.sample(o);
      a.unperturbed.sample(o);
    }
    for (Eigen::Index i = 0; i < md.state().n(); ++i) {
      const auto t = static_cast<std::size_t>(md.state().type[static_cast<std::size_t>(i)]);
      mv2[t] += md.state().mass[i] * md.state().v(0, i) * md.state().v(0, i);
      counts[t] += 1.0;
    }
  };
  // Origins on the sampling grid of the unperturbed run.
  while (md.step_count() % c.sample_interval != 0) main_step();
  for (std::size_t k = 0; k < c.origins; ++k) {
    auto branch = md;
    std::vector<perturbed_axis> forced;
    for (auto& a : axes) {
      a.b.add_origin(observe(md));
      a.unperturbed.add_origin(observe(md));
      const auto index = a.perturbed.add_origin(observe(branch));
      forced.push_back({a.axis, a.perturbed.signs(index)});
    }
    std::get<1>(branch.field().fields).set(c.force, std::move(forced), branch.step_count());
    branch.compute_forces();  // the force acts from the first half-kick after t_w
    for (std::uint64_t j = 1; j <= window; ++j) {
      branch.step();
      if (j % c.sample_interval == 0)
        for (auto& a : axes) a.perturbed.sample(observe(branch));
    }
    steps += window;
    for (std::uint64_t j = 0; j < spacing; ++j) main_step();
  }
  for (std::uint64_t j = spacing; j < window; ++j) main_step();  // close the last windows

  calibration_outcome out;
  out.data.lag = axes.front().b.lag_times();
  for (const auto& a : axes)
    for (std::size_t t = 0; t < n_species; ++t)
      out.data.components.push_back({s.species_table[t].name + (c.both_axes ? (a.axis == 0 ? "_x" : "_z") : ""),
                                     a.b.realisations(t), a.perturbed.realisations(t) - a.unperturbed.realisations(t)});
  for (std::size_t t = 0; t < n_species; ++t) out.kinetic_temperature.push_back(mv2[t] / counts[t]);
  out.steps = steps;
  out.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace edwards::testing
