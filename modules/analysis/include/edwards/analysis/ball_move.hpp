#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "edwards/core/rng.hpp"

namespace edwards::ball_move {

// The ball move of a chain over the minima of a map: a Markov chain whose state is a point x and
// whose energy is that of J(x), the minimum a descent from x reaches, with x confined to the ball
// of radius R about its own J(x) (a condition on x alone). The measure it samples is
//
//     P(J) ~ V_R(J) exp(-E_J / T),   V_R(J) = the part of the R-ball about J that the map takes to J,
//
// which is the ball's volume, the same for every J, wherever the basin of J holds the ball.
//
// A small random-walk step of x explores that ball slowly (tens of steps to cross it). The ball
// move draws the trial x' uniformly in the ball about the current J(x) instead, so one trial
// reaches any part of it, and every neighbouring minimum whose basin the ball overlaps:
//
//     q(x -> x') = 1[x' in B_R(J(x))] / |B_R|.
//
// The proposal depends on x only through J(x), so it is not symmetric: the reverse move exists only
// when x lies in the ball about J(x'). Both densities are 1 / |B_R| where they are not zero, so
// the Metropolis-Hastings ratio is exp(-(E_J' - E_J) / T) times the indicator that the reverse
// move exists: a trial is admissible when x' is within R of J(x') (the confinement) and x is
// within R of J(x') (the reverse proposal). Inadmissible trials are refused; admissible ones are
// accepted by Metropolis, and the chain is exact for the measure above.

// A point uniform in the unit ball of R^n: a Gaussian direction, scaled to radius u^(1/n).
// A pure function of (seed, stream): the same whatever the thread count.
[[nodiscard]] inline std::vector<double> unit_ball_point(std::uint64_t seed, std::uint64_t stream, std::size_t n) {
  const counter_rng rng(seed);
  std::vector<double> p(n);
  double norm2 = 0.0;
  for (std::size_t i = 0; i < n; i += 4) {
    const auto z = rng.normal4(0, i / 4, stream);
    for (std::size_t k = 0; k < 4 && i + k < n; ++k) {
      p[i + k] = z.z[k];
      norm2 += z.z[k] * z.z[k];
    }
  }
  const double u = rng.uniform4(1, 0, stream).u[0];
  const double scale = std::pow(u, 1.0 / static_cast<double>(n)) / std::sqrt(norm2);
  for (auto& v : p) v *= scale;
  return p;
}

// The reverse move exists: the current x lies within R of the trial's minimum J(x'). Distances in
// the caller's metric, the one R is measured in.
[[nodiscard]] inline bool reverse_move_exists(double current_to_trial_minimum, double radius) {
  return current_to_trial_minimum <= radius;
}
// The trial is admissible: x' within R of its own minimum J(x') (the confinement), and the reverse
// move exists.
[[nodiscard]] inline bool admissible(double trial_to_its_minimum, double current_to_trial_minimum, double radius) {
  return trial_to_its_minimum <= radius && reverse_move_exists(current_to_trial_minimum, radius);
}

}  // namespace edwards::ball_move
