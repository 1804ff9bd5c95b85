#include "edwards/analysis/population_annealing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/core.h>

#include "edwards/core/rng.hpp"

namespace edwards {

void population_options::validate() const {
  if (replicas < 2)
    throw std::invalid_argument(fmt::format("population_annealer: replicas = {} is out of range; accepted: >= 2", replicas));
  if (!(resample_below > 0.0 && resample_below <= 1.0))
    throw std::invalid_argument(
        fmt::format("population_annealer: resample_below = {} is out of range; accepted: (0, 1]", resample_below));
  if (steps_per_level < 1)
    throw std::invalid_argument(
        fmt::format("population_annealer: steps_per_level = {} is out of range; accepted: >= 1", steps_per_level));
}

namespace population {

namespace {
double max_of(std::span<const double> v) {
  double m = -std::numeric_limits<double>::infinity();
  for (double x : v) m = std::max(m, x);
  return m;
}
}  // namespace

double log_mean_exp(std::span<const double> log_w) {
  if (log_w.empty()) throw std::invalid_argument("population::log_mean_exp: no weights");
  const double m = max_of(log_w);
  double s = 0.0;
  for (double x : log_w) s += std::exp(x - m);
  return m + std::log(s / static_cast<double>(log_w.size()));
}

double effective_size(std::span<const double> log_w) {
  if (log_w.empty()) return 0.0;
  const double m = max_of(log_w);
  double s = 0.0, s2 = 0.0;
  for (double x : log_w) {
    const double w = std::exp(x - m);
    s += w;
    s2 += w * w;
  }
  return s * s / s2;
}

std::vector<std::size_t> systematic_resample(std::span<const double> log_w, double u) {
  if (!(u > 0.0 && u < 1.0))
    throw std::invalid_argument(fmt::format("population::systematic_resample: u = {} is out of range; accepted: (0, 1)", u));
  const std::size_t n = log_w.size();
  const double m = max_of(log_w);
  std::vector<double> cumulative(n);
  double s = 0.0;
  for (std::size_t r = 0; r < n; ++r) cumulative[r] = s += std::exp(log_w[r] - m);
  std::vector<std::size_t> parents;
  parents.reserve(n);
  std::size_t r = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // The k-th of n evenly spaced points, all shifted by the same u: the variance of the number of
    // copies is the least of the standard schemes (at most one from R w_r / sum w).
    const double point = (static_cast<double>(k) + u) / static_cast<double>(n) * s;
    while (r + 1 < n && cumulative[r] <= point) ++r;
    parents.push_back(r);
  }
  return parents;
}

std::size_t distinct(std::vector<std::uint64_t> ids) {
  std::sort(ids.begin(), ids.end());
  return static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
}

std::uint64_t replica_seed(std::uint64_t seed, std::uint64_t level_index, std::uint64_t replica) {
  // 53 bits: seeds are stored exactly as doubles in checkpoints (archive::put_integers).
  return splitmix64(splitmix64(splitmix64(seed) ^ level_index) ^ replica) & ((std::uint64_t{1} << 53) - 1);
}

double resampling_uniform(std::uint64_t seed, std::uint64_t level_index) {
  // Its own stream of the counter-based generator (rng_stream in rng.hpp uses 1-4), so it is
  // never one of the dynamics' draws.
  constexpr std::uint64_t resampling_stream = 5;
  return counter_rng(seed).uniform4(level_index, 0, resampling_stream).u[0];
}

std::uint64_t level_count(std::uint64_t duration, std::uint64_t steps_per_level) {
  return (duration + steps_per_level - 1) / steps_per_level;
}

}  // namespace population
}  // namespace edwards
