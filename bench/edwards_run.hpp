#pragma once
#include <cstdint>
#include <string>

#include "edwards/protocols/packing.hpp"

namespace edwards::bench {

struct shear_config {
  double mu = 0.3;
  double rate = 1e-4;
  double dt = 0.02;
  double skin = 0.2;
};

// Wall seconds per step of each phase of a sheared step, and of the work a run does besides
// stepping: one sample of shear's default observables, one H5MD frame.
struct phase_profile {
  double pairs = 0.0;       // contact loop and its block reduction
  double list = 0.0;        // displacement check and rebuilds of the neighbour list
  double integrator = 0.0;  // the rest of the step: kicks, drift, wrap, zeroing forces
  double sample = 0.0;      // per sample: energy, pressure tensor, T_kin, coordination, profile
  double frame = 0.0;       // per trajectory frame written
};

struct edwards_timing {
  double seconds = 0.0;      // wall clock of the stepping loop
  double cpu_seconds = 0.0;  // CPU time of the process over the loop (all its threads)
  double contacts_per_grain = 0.0;
  double pairs_per_grain = 0.0;
  std::uint64_t builds = 0;
  std::uint64_t fingerprint = 0;  // FNV-1a of the final x, v, w bits: detects any change of results
  phase_profile per_step;         // phases, seconds per step (sample and frame: per sample / frame)
  double bytes_per_grain = 0.0;   // resident memory the run added, per grain
};

// Shears the packing (linear profile start) for `steps` steps with the decks' physics on
// `threads` threads. With profile_dir non-empty, also times observables and a frame written there.
edwards_timing run_edwards(const packing& pk, const shear_config& c, long steps, unsigned threads,
                           const std::string& profile_dir = "");

// Wall seconds per step of the auxiliary model's sampler (E, E_block and its exact gradient,
// BAOAB, frictionless Hertz with the decks' G = 1, nu = 0.2) on the packing at rest, one thread.
double auxiliary_seconds_per_step(const packing& pk, double skin, long steps);

// Resident set size of this process now (bytes; /proc/self/statm).
double resident_bytes();

}  // namespace edwards::bench
