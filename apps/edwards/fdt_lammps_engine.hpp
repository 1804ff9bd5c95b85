#pragma once
// The LAMMPS backend as run_fdt's engine (fdt.hpp: fdt_engine): a lammps_dynamics behind the
// interface, and the factory `edwards fdt --backend lammps` passes to run_fdt. Header-only so that
// tests/lammps_backend runs run_fdt through exactly this. Only with the backend built.
#include <memory>
#include <utility>
#include <vector>

#include "edwards/lammps/lammps_dynamics.hpp"
#include "edwards/protocols/fdt.hpp"

namespace edwards::cli {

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
          }};
}

// The default options (a named object: GCC 12 miscompiles a braced default argument here).
inline fdt_engine_factory lammps_engine_factory() {
  const lammps_options defaults;
  return lammps_engine_factory(defaults);
}

}  // namespace edwards::cli
