#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "edwards/analysis/statistics.hpp"

namespace edwards {

// Thermodynamic consistency checks of a canonical energy curve <E>(T), for samplers that claim
// equilibrium (population annealing, replica exchange) and must prove it.
//
// In equilibrium at temperature T (weights exp(-E / T) on any set of states, with any density of
// states) the exact identity  d<E>/dT = Var(E) / T^2,  i.e.  d<E>/d ln T = Var(E) / T,  holds.
// A sampler that lags behind its schedule (frozen, not relaxed, not reweighted) breaks it: its
// <E> changes with T more slowly than its fluctuations say it should (or not at all).
//
// The check at level k compares the measured change of <E> across the neighbouring levels with
// the integral of Var(E)/T over ln T between them (Var/T taken as a power law of T between two
// levels: exact for harmonic systems), i.e. the ratio
//     R_k = (<E>_{k+1} - <E>_{k-1}) / int_{ln T_{k-1}}^{ln T_{k+1}} Var(E)/T d ln T
// (one-sided at the ends). R = 1 in equilibrium. Its error propagates the errors of the means and
// of the variances as independent (the levels come from different populations or are far apart).
struct energy_level {
  double temperature = 0.0;  // > 0, levels in increasing or decreasing order
  estimate mean;             // <E> and its error
  estimate variance;         // Var(E) over the canonical distribution and its error
};

struct fluctuation_check {
  double temperature = 0.0;
  estimate measured_change;    // <E> difference across the neighbours
  estimate predicted_change;   // the integral of Var/T over ln T
  estimate ratio;              // measured / predicted
  double z = 0.0;              // (ratio - 1) / error
  bool consistent = false;     // |z| <= k_sigma
};

// Needs >= 2 levels with distinct positive temperatures; throws std::invalid_argument otherwise.
// Where the predicted change is 0 (no variance at all) the ratio and z are NaN, not consistent.
[[nodiscard]] std::vector<fluctuation_check> check_fluctuations(std::span<const energy_level> levels,
                                                               double k_sigma = 2.0);

// Mean and variance of samples grouped in blocks (families of a population, independent runs),
// with errors from the bootstrap over blocks (the samples of a block are correlated, blocks are
// not). block[i] is the block of sample i. resamples >= 2.
struct block_moments {
  estimate mean, variance;
  std::size_t samples = 0, blocks = 0;
};
[[nodiscard]] block_moments moments_over_blocks(std::span<const double> x, std::span<const std::size_t> block,
                                                int resamples, std::uint64_t seed);

// The temperature at which a monotonic curve <E>(T) crosses a target energy, by linear
// interpolation in ln T between the bracketing levels; found = false when the target is outside
// the curve's range or the curve is not monotonic across the crossing.
struct crossing {
  bool found = false;
  std::string note;
  double temperature = 0.0;
  std::size_t lower = 0;  // index of the level below the crossing
};
[[nodiscard]] crossing find_crossing(std::span<const double> temperature, std::span<const double> energy,
                                     double target);

}  // namespace edwards
