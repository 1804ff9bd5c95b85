#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/summary.hpp"
#include "edwards/protocols/parameters.hpp"
#include "edwards/protocols/series_tools.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/core.h>

#include "edwards/contact/contact_time.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/background_drag.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/pressure_tensor.hpp"

namespace edwards {

namespace {

void require(bool ok, const char* field, double value, const char* range) {
  if (!ok) throw std::invalid_argument(fmt::format("pack: {} = {} is out of range; accepted: {}", field, value, range));
}

double grain_volume_sum(const particle_state& s) {
  return (4.0 / 3.0 * std::numbers::pi * s.radius.cube()).sum();
}

// Random sequential addition of non-overlapping grains into a cube sized for the gas fraction.
void place_random_gas(particle_state& s, lees_edwards_box& box, double fraction, std::uint64_t seed) {
  box = lees_edwards_box(std::cbrt(grain_volume_sum(s) / fraction));
  const counter_rng rng(seed);
  std::uint64_t draw = 0;
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000)
        throw std::runtime_error("pack: cannot place a non-overlapping gas; lower initial_fraction");
      const auto u = rng.uniform4(draw++, static_cast<std::uint64_t>(i), rng_stream::packing);
      const vec3 x(u.u[0] * box.length(), u.u[1] * box.length(), u.u[2] * box.length());
      bool free = true;
      for (Eigen::Index j = 0; j < i && free; ++j)
        free = box.minimum_image(vec3(x - s.x.col(j))).norm() > s.radius[i] + s.radius[j];
      if (free) {
        s.x.col(i) = x;
        break;
      }
    }
  }
}

struct sheared_servo_outcome {
  double mean_pressure = 0.0;   // over the second half, at the volume finally kept
  double pressure_error = 0.0;  // batch means over that half
  double strain = 0.0;
};

// A packing held at a pressure at rest is not at that pressure under shear: a frictional one
// prepared at 10 MPa loses two decades of pressure once sheared at its volume (it jams looser
// than its steady sheared state needs). So the volume is found under shear: sheared at
// shear_servo_rate with the box length servoed on the pressure averaged over 0.01 strain, for
// shear_servo_strain; the box is then set to the geometric mean length of the second half, and
// sheared on at that fixed volume for a quarter of the strain more to measure the pressure the
// constant-volume run will see.
template <class Dynamics>
sheared_servo_outcome shear_under_pressure_servo(Dynamics& md, const packing_parameters& p) {
  auto& st = md.state();
  const double dt = md.dt();
  md.box().set_shear_rate(p.shear_servo_rate);
  md.impose_streaming_profile();
  md.compute_forces();
  const auto steps_for = [&](double strain) {
    return static_cast<std::uint64_t>(std::ceil(strain / (p.shear_servo_rate * dt)));
  };
  const std::uint64_t servo_steps = steps_for(p.shear_servo_strain);
  const double smoothing = 1.0 / static_cast<double>(std::max<std::uint64_t>(1, steps_for(0.01)));
  const auto pressure_now = [&] {
    return measure_pressure_tensor(st, md.box(), md.totals().virial).trace() / 3.0;
  };
  double smoothed = pressure_now();
  double log_length_sum = 0.0;
  std::uint64_t averaged = 0;
  for (std::uint64_t step = 0; step < servo_steps; ++step) {
    md.step();
    smoothed += smoothing * (pressure_now() - smoothed);
    const double rate = std::clamp(p.shear_servo_gain * (smoothed - p.target_pressure) / p.target_pressure,
                                   -p.compression_rate, p.compression_rate);
    const double scale = std::exp(rate * dt);
    md.box().set_length(md.box().length() * scale);
    st.x *= scale;
    md.compute_forces();
    if (2 * step >= servo_steps) {
      log_length_sum += std::log(md.box().length());
      ++averaged;
    }
  }
  const double scale = std::exp(log_length_sum / static_cast<double>(averaged)) / md.box().length();
  md.box().set_length(md.box().length() * scale);
  st.x *= scale;
  md.compute_forces();
  // The pressure at the volume kept, every step, its error by batch means (10 batches).
  Eigen::VectorXd pressure(static_cast<Eigen::Index>(steps_for(0.25 * p.shear_servo_strain)));
  for (Eigen::Index k = 0; k < pressure.size(); ++k) {
    md.step();
    pressure(k) = pressure_now();
  }
  sheared_servo_outcome out;
  out.strain = md.box().strain();
  out.mean_pressure = pressure.mean();
  out.pressure_error = batch_mean_error(pressure);
  return out;
}

}  // namespace

void packing_parameters::validate() const {
  require(grains >= 2, "grains", grains, ">= 2");
  require(large_fraction >= 0.0 && large_fraction <= 1.0, "large_fraction", large_fraction, "[0, 1]");
  require(!species_table.empty(), "species", 0, "at least one species");
  require(target_pressure > 0.0 || target_fraction > 0.0, "target_pressure", target_pressure, "> 0");
  require(target_fraction >= 0.0 && target_fraction < 0.74, "target_fraction", target_fraction, "[0, 0.74)");
  require(initial_fraction > 0.0 && initial_fraction <= 0.4, "initial_fraction", initial_fraction, "(0, 0.4]");
  require(dt >= 0.0, "dt", dt, ">= 0 (0: automatic)");
  require(drag_rate >= 0.0, "drag_rate", drag_rate, ">= 0");
  require(compression_rate > 0.0, "compression_rate", compression_rate, "> 0");
  require(servo_gain > 0.0, "servo_gain", servo_gain, "> 0");
  require(pressure_tolerance > 0.0 && pressure_tolerance < 1.0, "pressure_tolerance", pressure_tolerance, "(0, 1)");
  require(kinetic_tolerance > 0.0, "kinetic_tolerance", kinetic_tolerance, "> 0");
  require(max_steps > 0, "max_steps", static_cast<double>(max_steps), "> 0");
  require(shear_servo_strain >= 0.0 && shear_servo_strain <= 100.0, "shear_servo_strain", shear_servo_strain,
          "[0, 100] (0: no sheared servo)");
  require(shear_servo_rate > 0.0 && shear_servo_rate <= 1e-2, "shear_servo_rate", shear_servo_rate, "(0, 1e-2]");
  require(shear_servo_gain > 0.0, "shear_servo_gain", shear_servo_gain, "> 0");
  contact.validate();
}

double volume_fraction(const particle_state& s, const lees_edwards_box& box) {
  return grain_volume_sum(s) / box.volume();
}

packing prepare_packing(const packing_parameters& p, const progress_callback& progress) {
  p.validate();
  // With friction (c.friction > 0) the grains are compressed with Mindlin springs and Coulomb
  // sliding from the first contact on, as a frictional sample is prepared: it jams looser and with
  // fewer contacts than a frictionless one at the same pressure (PHYSICS.md section 4).
  const contact_parameters& c = p.contact;

  particle_state s;
  s.species_table = p.species_table;
  std::vector<int> types(static_cast<std::size_t>(p.grains));
  const int large = static_cast<int>(std::lround(p.large_fraction * p.grains));
  for (int i = 0; i < p.grains; ++i)
    types[static_cast<std::size_t>(i)] = (i < large || p.species_table.size() == 1) ? 0 : 1;
  s.resize(types);
  lees_edwards_box box;
  place_random_gas(s, box, p.initial_fraction, p.seed);

  const double pressure_scale = p.target_fraction > 0.0 ? 1e-3 : p.target_pressure;
  const auto tc = hertz_contact_time(s.species_table, c, pressure_scale);
  const double dt = p.dt > 0.0 ? p.dt : default_dt_fraction * tc.contact_time;
  check_time_step(dt, tc, pressure_scale);

  return with_contact_law(c, [&](auto law) {
    using field_t = composite_field<pair_force_field<decltype(law)>, background_drag>;
    const double skin = 0.1 * s.max_radius();
    dem_dynamics<field_t> md(s, box, field_t{{pair_force_field<decltype(law)>(law, skin), background_drag{p.drag_rate}}},
                             dt);
    auto& st = md.state();
    std::uint64_t settled = 0;
    bool converged = false;
    double pressure = 0.0;
    for (std::uint64_t step = 0; step < p.max_steps; ++step) {
      md.step();
      pressure = measure_pressure_tensor(st, md.box(), md.totals().virial).trace() / 3.0;
      // Box rate: towards the target fraction at the largest rate, or a pressure servo.
      double rate;
      if (p.target_fraction > 0.0) {
        const double phi = volume_fraction(st, md.box());
        rate = std::clamp(std::log(phi / p.target_fraction) / (3.0 * dt), -p.compression_rate, p.compression_rate);
      } else {
        rate = std::clamp(p.servo_gain * (pressure - p.target_pressure) / p.target_pressure, -p.compression_rate,
                          p.compression_rate);
      }
      const double scale = std::exp(rate * dt);
      md.box().set_length(md.box().length() * scale);
      st.x *= scale;
      md.compute_forces();

      const double ke = measure_energies(st, md.box(), md.totals()).kinetic;
      const double target_err = p.target_fraction > 0.0
                                    ? std::abs(volume_fraction(st, md.box()) / p.target_fraction - 1.0)
                                    : std::abs(pressure / p.target_pressure - 1.0);
      const bool at_rest = md.totals().energy > 0.0 && ke < p.kinetic_tolerance * md.totals().energy;
      settled = (target_err < p.pressure_tolerance && at_rest) ? settled + 1 : 0;
      if (progress && step % 5000 == 0) progress(step, volume_fraction(st, md.box()), pressure);
      if (settled >= 200) {
        converged = true;
        break;
      }
    }
    sheared_servo_outcome servo;
    if (converged && p.shear_servo_strain > 0.0) {
      std::get<1>(md.field().fields).rate = 0.0;  // the run that follows shears without drag
      servo = shear_under_pressure_servo(md, p);
    }
    // Leave the packing exactly at rest: its residual velocities are below the tolerance anyway
    // (after a sheared servo, the run that starts from it imposes its own streaming profile).
    st.v.setZero();
    st.w.setZero();
    md.box().set_shear_rate(0.0);
    packing out{st, md.box(), measure_packing(st, md.box(), c)};
    out.report.sheared_pressure = servo.mean_pressure;
    out.report.sheared_pressure_error = servo.pressure_error;
    out.report.servo_strain = servo.strain;
    out.report.steps = md.step_count();
    out.report.dt = dt;
    out.report.converged = converged;
    return out;
  });
}

}  // namespace edwards

namespace edwards {

packing_report measure_packing(const particle_state& s, const lees_edwards_box& box, const contact_parameters& c) {
  packing_report r;
  particle_state copy = s;
  contact_parameters elastic = c;
  elastic.damping = "none";
  elastic.friction = 0.0;
  const auto totals = with_contact_law(elastic, [&](auto law) {
    pair_force_field<decltype(law)> field(law, 0.1 * s.max_radius());
    copy.f.setZero();
    copy.torque.setZero();
    return field.accumulate(copy, box, 0.0, 0);
  });
  r.pressure = measure_pressure_tensor(s, box, totals.virial).trace() / 3.0;
  r.energy = totals.energy;
  const auto pairs = contact_pairs(s, box);
  // Rattlers: fewer than 4 contacts without friction (d + 1), fewer than 2 with it (two contacts
  // with tangential forces can hold a grain; at z ~ 5 the frictionless rule peels every grain).
  const auto z = measure_coordination(s.size(), pairs, c.friction > 0.0 ? 2 : 4);
  r.coordination = z.z;
  r.coordination_no_rattlers = z.z_no_rattlers;
  r.rattlers = static_cast<int>(z.rattlers);
  for (const auto& pr : pairs) {
    const double d = box.minimum_image(vec3(s.x.col(pr.i) - s.x.col(pr.j))).norm();
    r.max_overlap = std::max(r.max_overlap, (s.radius[pr.i] + s.radius[pr.j] - d) /
                                                std::min(s.radius[pr.i], s.radius[pr.j]));
  }
  r.fraction = volume_fraction(s, box);
  r.friction = c.friction;
  r.kinetic_energy = measure_energies(s, box, totals).kinetic;
  return r;
}

void record_packing(io::run_metadata& meta, const packing_parameters& p, const packing_report& r) {
  meta.set("grains", static_cast<std::int64_t>(p.grains)).set("large_fraction", p.large_fraction);
  meta.set("target_pressure", p.target_pressure).set("target_fraction", p.target_fraction);
  meta.set("initial_fraction", p.initial_fraction).set("drag_rate", p.drag_rate);
  meta.set("compression_rate", p.compression_rate).set("servo_gain", p.servo_gain);
  meta.set("pressure_tolerance", p.pressure_tolerance).set("kinetic_tolerance", p.kinetic_tolerance);
  meta.set("measured_fraction", r.fraction).set("measured_pressure", r.pressure);
  meta.set("coordination", r.coordination).set("coordination_no_rattlers", r.coordination_no_rattlers);
  meta.set("rattlers", static_cast<std::int64_t>(r.rattlers)).set("max_overlap", r.max_overlap);
  meta.set("preparation_steps", static_cast<std::int64_t>(r.steps)).set("dt", r.dt);
  meta.set("converged", static_cast<std::int64_t>(r.converged));
  meta.set("shear_servo_strain", p.shear_servo_strain).set("shear_servo_rate", p.shear_servo_rate);
  meta.set("shear_servo_gain", p.shear_servo_gain);
  if (p.shear_servo_strain > 0.0) meta.set("sheared_pressure", r.sheared_pressure);
  record_contact(meta, p.contact);
}

void write_packing_summary(const std::string& output, const packing_report& r, const io::run_metadata& meta) {
  summary_writer w(meta);
  w.text("/output", output);
  w.number("/volume_fraction", r.fraction);
  // A packing at rest has no error bars: these are measurements of one state.
  w.number("/pressure", r.pressure).number("/pressure_mpa", r.pressure * meta.units.pressure_pa() / 1e6);
  w.number("/coordination", r.coordination).number("/coordination_no_rattlers", r.coordination_no_rattlers);
  w.integer("/rattlers", r.rattlers).number("/max_overlap", r.max_overlap);
  w.number("/energy", r.energy).number("/energy_paper_units", w.to_paper(r.energy, "energy"));
  w.number("/kinetic_energy", r.kinetic_energy);
  w.integer("/steps", static_cast<std::int64_t>(r.steps)).number("/dt", r.dt).flag("/converged", r.converged);
  w.number("/friction", r.friction);
  if (r.servo_strain > 0.0) {
    w.number("/sheared_pressure/value", r.sheared_pressure).number("/sheared_pressure/error", r.sheared_pressure_error);
    w.number("/sheared_pressure_mpa/value", r.sheared_pressure * meta.units.pressure_pa() / 1e6);
    w.number("/sheared_pressure_mpa/error", r.sheared_pressure_error * meta.units.pressure_pa() / 1e6);
    w.number("/servo_strain", r.servo_strain);
  }
  w.write(summary_path(output));
}

}  // namespace edwards
