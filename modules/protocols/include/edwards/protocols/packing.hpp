#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/species.hpp"
#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/io/run_metadata.hpp"

namespace edwards {

// How to prepare a packing (PHYSICS.md section 4): a random gas, isotropic compression with
// dissipation, then a pressure servo (compression and extension) at fixed shape until the packing
// holds the target pressure at rest. Frictionless unless contact.friction > 0: then the
// compression and the servo run with friction on (a frictional packing at the target pressure).
// The packing file holds positions, not the tangential springs: a run that starts from it starts
// with them at zero (they rebuild within a fraction of the strain a shear's transient erases).
struct packing_parameters {
  int grains = 200;
  double large_fraction = 0.5;         // number fraction of the first species
  std::vector<species> species_table = paper_species();
  double target_pressure = 3.45e-4;    // 10 MPa for glass (G = 29 GPa)
  double target_fraction = 0.0;        // if > 0: prepare at this volume fraction instead
  double initial_fraction = 0.30;      // of the random gas
  std::uint64_t seed = 1;
  contact_parameters contact{};        // the contact law during preparation (friction included)
  double dt = 0.0;                     // 0: t_c / 50 at the target pressure
  double drag_rate = 0.05;             // background drag while preparing (1/time)
  double compression_rate = 2e-3;      // largest |d ln L / dt|
  double servo_gain = 2e-3;            // d ln L / dt = gain (P - P_target) / P_target
  double pressure_tolerance = 2e-3;    // relative, to stop the servo
  double kinetic_tolerance = 1e-8;     // kinetic / elastic energy, to call the packing at rest
  std::uint64_t max_steps = 2'000'000;
  // If > 0: after the servo at rest, shear at shear_servo_rate for this strain with the box servoed
  // on the sheared pressure, then keep the second half's mean volume: a packing whose pressure
  // *during shear* at constant volume is the target (prepare_packing's comments say why).
  double shear_servo_strain = 0.0;
  double shear_servo_rate = 1e-4;
  double shear_servo_gain = 2e-5;      // d ln L / dt = gain (P_sheared - P_target) / P_target

  void validate() const;  // throws std::invalid_argument naming field, value, accepted range
};

struct packing_report {
  double fraction = 0.0;
  double pressure = 0.0;
  double coordination = 0.0;              // 2 contacts / N
  double coordination_no_rattlers = 0.0;  // over grains with >= 4 contacts, iteratively
  int rattlers = 0;
  double energy = 0.0;                    // elastic energy
  double kinetic_energy = 0.0;
  double max_overlap = 0.0;               // relative to the smaller radius of the pair
  std::uint64_t steps = 0;
  double dt = 0.0;
  bool converged = false;
  double friction = 0.0;                  // mu of the contact law it was prepared with
  double sheared_pressure = 0.0;          // with a sheared servo: mean pressure under shear at the kept volume
  double sheared_pressure_error = 0.0;
  double servo_strain = 0.0;              // strain of the state written (0 without a sheared servo)
};

struct packing {
  particle_state state;
  lees_edwards_box box;
  packing_report report;
};

using progress_callback = std::function<void(std::uint64_t step, double fraction, double pressure)>;

packing prepare_packing(const packing_parameters& p, const progress_callback& progress = {});

// Measures a state without changing it: volume fraction, virial pressure, coordination (with and
// without rattlers), elastic and kinetic energy, the largest relative overlap.
packing_report measure_packing(const particle_state& s, const lees_edwards_box& box, const contact_parameters& c);

double volume_fraction(const particle_state& s, const lees_edwards_box& box);

// Records the preparation's parameters and its measured outcome in a file's metadata.
void record_packing(io::run_metadata& meta, const packing_parameters& p, const packing_report& r);
// summary.json of a packing (docs/reference/summary.md): the measured outcome, for the file
// `output` (written beside it: summary_path(output)). meta as record_packing left it.
void write_packing_summary(const std::string& output, const packing_report& r, const io::run_metadata& meta);

}  // namespace edwards
