#pragma once
#include <cstdint>

#include "edwards/core/state.hpp"
#include "edwards/ensembles/auxiliary_field.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// The nearest blocked state of a configuration: a local minimum of E at fixed volume, found by
// FIRE (Bitzek, Koskinen, Gaehler, Moseler & Gumbsch, PRL 97, 170201, 2006): damped dynamics whose
// velocity is turned towards the force and whose step grows while the power F . v stays positive,
// and is reset (velocities zeroed, step shrunk) when it turns negative. Plain damped dynamics (the
// sampler at a low temperature) needs far more steps near jamming, where the softest modes are
// orders of magnitude softer than the contacts: a 5000-step quench left about 90 % of the states
// short of the 1e-3 force-balance criterion (docs/tutorial.md, 4b).
//
// The variant is FIRE 2.0 (Guenole, Noehring, Vaid, Houlle, Xie, Prakash, Bitzek, Comput. Mater.
// Sci. 175, 109584, 2020), with its semi-implicit Euler step: the power is taken before the step,
// from the force and the velocity the last step left; on P <= 0 the grains go back half their last
// move (the overshoot past the valley's floor) and the step shrinks, but never below dt_min; during
// the first delay_steps steps it does not shrink (the first, from rest, has P = 0); the
// velocity mixing is inside the Euler step, between the kick and the drift. The paper's defaults
// (N_delay 20, alpha_start 0.25, f_alpha 0.99, f_inc 1.1, f_dec 0.5, dt_min 0.02 dt_initial), with
// a longer dt_max than FIRE 1 could take (below).
//
// Converged: every grain's |F_a| below force_tolerance times the mean contact force (the
// `blocked` criterion of blocked_state.hpp), or stress-free: no contact left, or E fallen below
// energy_floor times its starting value (an unjammed configuration relaxing to E = 0, whose
// vanishing forces a relative criterion never catches: at the 10 MPa packing's volume, 60 of 64
// random-start replicas went from E ~ 1e-4 to 1e-21 and spent the whole step budget there).
struct fire_parameters {
  std::uint64_t max_steps = 50000;
  double force_tolerance = 5e-4;  // below the blocked criterion (1e-3), so converged states pass it
  double energy_floor = 1e-12;    // relative to E at the start: below it, stress-free
  // 0: 0.05 / sqrt(kappa), kappa the field's bound on the largest mass-weighted curvature of E
  // (hessian_bound) at the start. dt_max = dt_max_factor dt_initial = 3 / sqrt(kappa). kappa is a
  // Gershgorin bound, 2 to 10 times the largest curvature itself, so this is 0.9 to 2.1 /
  // sqrt(lambda_max), about the semi-implicit Euler step's stability limit. FIRE 1 stalled near
  // there on sampled states (max |F_a| / <f> ~ 2 for 1e5 steps) and was held to 0.5 / sqrt(kappa);
  // FIRE 2.0's half step back and dt_min take the overshoots. On the exchange's random-start trials
  // 2 / sqrt(kappa) took 4056 FIRE steps per trial, 1 of 954 quenches unconverged, against 7606 and
  // 3 of 992 with 1 / sqrt(kappa) and 13991 and 16 of 932 with 0.5 / sqrt(kappa) (FIRE 1: 16350, 30
  // of 969). 3 / sqrt(kappa) against 2 on a 30-sweep exchange (docs/performance.md, 2026-12-24
  // 18:00): 2172 against 2584 steps per trial from the sheared start, 2815 against 3502 from the
  // random one, none unconverged; 3.5 / sqrt(kappa) left one trial unconverged, 4 took more steps.
  double dt_initial = 0.0;
  double dt_max_factor = 60.0;
  double dt_min_factor = 0.02;  // dt_min = dt_min_factor dt_initial, the paper's 0.02 dt_MD
  double max_move = 0.02;       // largest displacement per step, in units of the smallest radius
  int delay_steps = 20;         // N_delay: steps of positive power before the step may grow
  double dt_grow = 1.1, dt_shrink = 0.5;
  double alpha_start = 0.25, alpha_shrink = 0.99;

  void validate() const;  // throws std::invalid_argument naming field, value and accepted range
};

struct fire_report {
  std::uint64_t steps = 0;
  bool converged = false;
  bool stress_free = false;       // ended without contacts, or with E below the energy floor
  double max_force_ratio = 0.0;   // max_a |F_a| / <f> at the end
  double energy = 0.0;            // E at the end
};

// Minimises E (the field's Hertz energy; its weights are not used) from s in place: positions
// change, velocities are left at zero. The field's last evaluation is of the final state, without
// the E_block gradient (evaluate_energy: block_forces() is zero; evaluate() again for it).
fire_report fire_minimize(particle_state& s, const lees_edwards_box& box, auxiliary_field& field,
                          const fire_parameters& p = {});

}  // namespace edwards
