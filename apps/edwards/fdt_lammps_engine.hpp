#pragma once
// The LAMMPS backend as run_fdt's engine (fdt.hpp: fdt_engine): a lammps_dynamics behind the
// interface, and the factory `edwards fdt --backend lammps` passes to run_fdt. Header-only so that
// tests/lammps_backend runs run_fdt through exactly this. Only with the backend built.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "edwards/lammps/lammps_dynamics.hpp"
#include "edwards/observables/archive.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"

namespace edwards::cli {

// The backend's fork data (lammps_fork_data) in a checkpoint's archive, under `key`: the
// kinematics (x, v, w, f, torque, image: 3 x N), the box and clock (key.scalars: length, rate,
// strain, time), the step, the totals, the contact numbers and the tangential springs (every
// grain's contact-history record, concatenated: key.springs.lengths, one length per grain;
// key.springs.records, 1 x their sum; key.springs.values). Doubles as they are: bit-exact.
inline void save_fork_data(const lammps_fork_data& d, archive& a, const std::string& key) {
  save_kinematics(d.state, a, key);
  Eigen::MatrixXd scalars(1, 4);
  scalars << d.box.length(), d.box.shear_rate(), d.box.strain(), d.time;
  a.put(key + ".scalars", std::move(scalars));
  a.put_integers(key + ".step", {static_cast<std::int64_t>(d.step)});
  a.put(key + ".totals", totals_matrix(d.totals));
  a.put_integers(key + ".contact_numbers", {d.contact_numbers.begin(), d.contact_numbers.end()});
  std::vector<std::int64_t> lengths;
  std::size_t total = 0;
  for (const auto& r : d.springs) {
    lengths.push_back(static_cast<std::int64_t>(r.size()));
    total += r.size();
  }
  Eigen::MatrixXd records(1, static_cast<Eigen::Index>(total));
  Eigen::Index at = 0;
  for (const auto& r : d.springs)
    for (const double v : r) records(0, at++) = v;
  a.put_integers(key + ".springs.values", {d.spring_values});
  if (!lengths.empty()) {  // frictionless: none
    a.put_integers(key + ".springs.lengths", lengths);
    a.put(key + ".springs.records", std::move(records));
  }
}

// Back, onto `base` (the checkpoint's packing: species, radii, masses, ids of the same grains).
inline lammps_fork_data load_fork_data(const particle_state& base, const archive& a, const std::string& key) {
  lammps_fork_data d;
  d.state = base;
  restore_kinematics(d.state, a, key);
  const auto& scalars = a.matrix(key + ".scalars", 1, 4);
  d.box = lees_edwards_box(scalars(0, 0), scalars(0, 1), scalars(0, 2));
  d.time = scalars(0, 3);
  const auto step = a.get_integers(key + ".step");
  if (step.size() != 1 || step[0] < 0) throw std::invalid_argument("checkpoint: '" + key + ".step' is not one step >= 0");
  d.step = static_cast<std::uint64_t>(step[0]);
  d.totals = totals_from(a.matrix(key + ".totals"), key + ".totals");
  for (const auto c : a.get_integers(key + ".contact_numbers")) d.contact_numbers.push_back(static_cast<int>(c));
  const auto values = a.get_integers(key + ".springs.values");
  if (values.size() != 1 || values[0] < 0)
    throw std::invalid_argument("checkpoint: '" + key + ".springs.values' is not one count >= 0");
  d.spring_values = static_cast<int>(values[0]);
  if (!a.contains(key + ".springs.lengths")) return d;  // frictionless
  const auto lengths = a.get_integers(key + ".springs.lengths");
  const auto& records = a.matrix(key + ".springs.records");
  Eigen::Index at = 0;
  for (const auto len : lengths) {
    if (len < 0 || records.rows() != 1 || at + len > records.cols())
      throw std::invalid_argument(fmt::format("checkpoint: '{}.springs.lengths' does not fit its {} x {} records", key,
                                              records.rows(), records.cols()));
    std::vector<double> r(static_cast<std::size_t>(len));
    for (auto& v : r) v = records(0, at++);
    d.springs.push_back(std::move(r));
  }
  if (at != records.cols())
    throw std::invalid_argument(fmt::format("checkpoint: '{}.springs.records' has {} values, its lengths sum to {}", key,
                                            records.cols(), at));
  return d;
}

class lammps_engine final : public fdt_engine {
 public:
  explicit lammps_engine(lammps_dynamics d) : d_(std::move(d)) {}
  void advance(std::uint64_t steps) override { d_.advance(steps); }
  [[nodiscard]] const particle_state& state() const override { return d_.state(); }
  [[nodiscard]] const lees_edwards_box& box() const override { return d_.box(); }
  [[nodiscard]] double time() const override { return d_.time(); }
  [[nodiscard]] std::uint64_t step_count() const override { return d_.step_count(); }
  [[nodiscard]] double dt() const override { return d_.dt(); }
  [[nodiscard]] const force_totals& totals() const override { return d_.totals(); }
  [[nodiscard]] const std::vector<int>& contact_numbers() const override { return d_.contact_numbers(); }
  [[nodiscard]] std::unique_ptr<fdt_engine> fork() const override {
    return std::make_unique<lammps_engine>(d_.fork());
  }
  void perturb(double f, std::vector<perturbed_axis> axes) override {
    d_.set_perturbation(f, std::move(axes), d_.step_count());
  }
  [[nodiscard]] int rank() const override { return d_.rank(); }
  [[nodiscard]] int ranks() const override { return d_.ranks(); }
  // Checkpoints: the fork data (run_fdt saves only where the run continues in a fork anyway).
  [[nodiscard]] bool saves() const override { return true; }
  void save(archive& a, const std::string& key) const override { save_fork_data(d_.fork_data(), a, key); }
  [[nodiscard]] const lammps_dynamics& dynamics() const { return d_; }

 private:
  lammps_dynamics d_;
};

// Each start sets LAMMPS up on the given state (its setup computes the forces, as the native
// start does) and continues in a fork of it, whose cell leads by one step: from the first step
// on, the force of step n sees the strain of step n, as in dem_dynamics (lammps_dynamics::fork).
// `options.contact` and `options.dt` are replaced by the run's (and checked with the rest when
// LAMMPS starts); the other options (skin, log, ...) are the factory's.
inline fdt_engine_factory lammps_engine_factory(const lammps_options& options) {
  return {"lammps", [options](const particle_state& s, const lees_edwards_box& box, const contact_parameters& contact,
                              double dt, std::uint64_t step, double time) -> std::unique_ptr<fdt_engine> {
            lammps_options o = options;
            o.contact = contact;
            o.dt = dt;
            lammps_dynamics first(s, box, o);
            first.set_clock(step, time);
            return std::make_unique<lammps_engine>(first.fork());
          },
          // A restart: the fork the saved data makes (the same path as fork()).
          [options](const particle_state& base, const archive& a, const std::string& key,
                    const contact_parameters& contact, double dt) -> std::unique_ptr<fdt_engine> {
            lammps_options o = options;
            o.contact = contact;
            o.dt = dt;
            return std::make_unique<lammps_engine>(lammps_dynamics::from_fork_data(load_fork_data(base, a, key), o));
          }};
}

// The default options (a named object: GCC 12 miscompiles a braced default argument here).
inline fdt_engine_factory lammps_engine_factory() {
  const lammps_options defaults;
  return lammps_engine_factory(defaults);
}

}  // namespace edwards::cli
