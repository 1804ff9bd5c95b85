#pragma once
// The stages of `edwards reproduce` and their lengths, full and quick (cmd_reproduce.cpp runs
// them). Why each length is what it is: the comments of reproduce_plan() in reproduce_plan.cpp.
#include <algorithm>
#include <string>
#include <vector>

namespace edwards::cli {

// Stage lengths. The frictionless fdt stage carries the question of the paper (one T_dyn for both
// species), so it gets independent trajectories run on both cores (pooled, errors over
// trajectories; docs/tutorial.md, "Statistics"), each with a transient of one strain: the error
// test (tests/experiments_fdt/test_fdt_errors.cpp) found trajectories from one packing still
// correlated after 0.3 strain. The frictional stage runs beside it as one trajectory.
struct fdt_stage {
  int origins, lags, trajectories;
  double window, transient;
  std::vector<std::string> forces;
  // `fdt --axes`: x, the paper's axis, for the stages the Edwards stages read (their T_dyn is the
  // paper's); the pooled stage runs x and z at once (reproduce_plan.cpp).
  std::string axes = "x";
};

// The quasi-static plateau (issue 11, item 5): T_dyn and T_kin against the shear rate, one
// `edwards sweep` of frictionless fdt points on the run's packing, rates given in the paper's units.
struct sweep_stage {
  std::vector<double> rates_paper;  // the paper's rate is 1e-4 (5.8e-5 in R1 units)
  int origins, lags, trajectories;
  double window, transient;
  std::string force;                // reduced units
};

// Independent packings pooled (issue 11, item 1): the species ratio to 0.05 needs about 20 times
// the statistics of the frictionless stage, and the error test across packings as well as across
// trajectories (docs/tutorial.md 3, "The species ratio resolved"). One fdt run per packing,
// then `edwards pool`, which pools each force over the packings that ran it.
struct pooled_stage {
  int packings;
  // The first min(larger_force_packings, packings) packings also run `larger_forces`, ahead of
  // fdt.forces: a force whose ratio is resolved with few packings need not cost a window per
  // origin on all of them (reproduce_plan.cpp). Ahead, so that the pool's first force (its
  // order is that of the first input) is the larger force, as in the other fdt stages.
  int larger_force_packings;
  fdt_stage fdt;                           // every packing's; fdt.forces: the forces all of them run
  std::vector<std::string> larger_forces;  // empty: every packing runs fdt.forces alone
  // The packings' volumes are found under shear (`pack --shear-servo-strain`), so that every
  // packing shears at the target pressure: compressed at rest, 8 packings sheared at 6.9-17 MPa
  // and their T_dyn followed that pressure (correlation 0.93 large, 0.99 small), an offset that
  // the servo removes (docs/tutorial.md 3, "Errors over packings").
  double servo_strain = 2.0;

  [[nodiscard]] int larger_packings() const { return std::min(larger_force_packings, packings); }
  // The forces of packing k (0 .. packings - 1): larger_forces then fdt.forces for the first
  // larger_packings(), fdt.forces for the others.
  [[nodiscard]] std::vector<std::string> forces_of(int k) const {
    std::vector<std::string> f = k < larger_packings() ? larger_forces : std::vector<std::string>{};
    f.insert(f.end(), fdt.forces.begin(), fdt.forces.end());
    return f;
  }
};

struct stage_plan {
  fdt_stage frictionless, frictional;
  pooled_stage pooled;
  sweep_stage rate_sweep;
  std::string anneal_scale;
  std::vector<std::string> population;  // options of the population stage
  std::vector<std::string> exchange;    // options of the replica-exchange stage (an `edwards population` too)
  std::string frames_strain;            // the long shear whose frames give the inherent structures
  double frictional_servo_strain = 2.0;   // strain of the frictional packing's sheared servo
  // Strain of the main frictionless packing's sheared servo, full and quick: its volume is found
  // under shear, as the pooled packings' are, so that the fdt stage and the Edwards stages (which
  // read it) run at the target pressure *during* shear (compressed at rest, seed 1 sheared at
  // 15.35 MPa, not 10). 0.5 strain left the quick run's packing at 14.7 MPa (not converged); 2
  // cost ~3 s.
  double frictionless_servo_strain = 2.0;
  // Time step of the frictionless stages (the main fdt, the pooled packings, the rate sweep, the
  // shear for the inherent structures), as a fraction of the Hertz contact time t_c at the target
  // pressure: t_c / 25, not the code's default t_c / 50, because the frictionless observables have
  // converged there: sheared 40 strain at t_c / 100, 50, 25 and 12.5, pressure, E, shear stress, z
  // and T_kin agree within 1-2 sigma with no trend, and the pooled stage at t_c / 25 gives the T_dyn
  // and species ratios of t_c / 50 within 1.6 sigma for half the steps (docs/tutorial.md 2, "The
  // time step"). The frictional stage keeps t_c / 50: its T_kin jumped by 30-40 % between
  // neighbouring steps in the same series.
  double frictionless_dt_fraction = 1.0 / 25.0;
};

// The full run's stages, or the quick run's (a smoke run of every stage, under 2 minutes).
stage_plan reproduce_plan(bool quick);

}  // namespace edwards::cli
