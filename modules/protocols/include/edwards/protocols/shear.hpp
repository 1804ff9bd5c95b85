#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/run_control.hpp"

namespace edwards {

// Shear a packing at constant volume with Lees-Edwards boundaries (PHYSICS.md section 3).
struct shear_parameters {
  contact_parameters contact{};
  double shear_rate = 1e-4;
  double strain = 1.0;                // run length in strain units, unless steps > 0
  std::uint64_t steps = 0;
  double dt = 0.0;                    // 0: t_c / 50 at the packing's pressure
  std::uint64_t sample_every = 0;     // 0: about 2000 samples over the run
  std::uint64_t frame_every = 0;      // trajectory frames; 0: first and last only
  std::size_t profile_bins = 10;
  double transient_fraction = 0.5;    // averages in the summary skip this fraction of the run
  bool keep_velocities = false;       // else start from the linear profile v_y = rate (z - L/2)
  std::string output = "shear.h5";
  run_control::options control{};

  void validate() const;
};

struct species_value {
  std::string species;
  double value = 0.0;
};

// Averages over the run after the transient.
struct shear_summary {
  std::uint64_t steps = 0;
  double dt = 0.0;
  double strain = 0.0;
  double pressure = 0.0, pressure_sd = 0.0;
  double shear_stress = 0.0;          // -sigma_yz, positive when the packing resists the shear
  double stress_ratio = 0.0;          // shear stress / pressure
  double energy = 0.0, energy_sd = 0.0;
  double coordination = 0.0;
  std::vector<species_value> kinetic_temperature_x;
  double profile_shear_rate = 0.0;    // slope of the mean v_y(z)
  double profile_rms_deviation = 0.0; // from a linear profile, relative to rate L
  double steps_per_second = 0.0;
  bool interrupted = false;
};

std::uint64_t shear_steps(const shear_parameters& p, double dt);

// Runs the shear from a packing, writes `p.output` (H5MD trajectory + observables) and returns the
// summary. On SIGINT/SIGTERM it stops at the next step, writes what it has and sets interrupted.
shear_summary run_shear(const io::loaded_packing& start, const shear_parameters& p, io::run_metadata meta);

std::string format_summary(const shear_summary& s);

}  // namespace edwards
