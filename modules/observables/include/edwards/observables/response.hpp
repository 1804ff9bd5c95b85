#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/observables/observable.hpp"
#include "edwards/observables/time_origins.hpp"

namespace edwards {

// Balanced random signs eps_i = +-1 for one time origin: within every species exactly half the
// grains get +1 and half -1, so a force f eps_i has zero net total. Each grain's key is a
// counter-rng uniform of (seed, origin_index, grain id) on stream rng_stream::response_signs;
// sorting a species by key is a uniformly random permutation, independent of the grains'
// storage order. The first half in that order gets +1. A species with an odd count leaves
// its last grain in that order unperturbed (eps = 0). Indexed like the state's columns.
std::vector<double> balanced_signs(const particle_state& s, std::uint64_t seed, std::uint64_t origin_index);

// Integrated response per species along one axis, for many time origins t_w:
//   chi_s(t, t_w) = < eps_i (x_i(t) - x_i(t_w)) >_{i in s, eps_i != 0} / f
// where from t_w on a force f eps_i along the axis acts on the grains (perturbation_force, fed
// with signs(k)). The observable does not apply the force; it draws the signs (balanced_signs
// with origin_index = k, the origin's index) and measures. Same origins and lag grid as msd.
class response {
 public:
  response(double amplitude, std::uint64_t seed, std::uint64_t sample_interval = 1, std::size_t max_lags = 0,
           int axis = 0);

  // Takes the current state as origin k = origin_count(), draws its signs; returns k.
  std::size_t add_origin(const observation& obs);
  void sample(const observation& obs);
  void reset();
  [[nodiscard]] std::string name() const { return "response"; }
  // "response" (mean over origins on the common grid), then "response_origin_<k>".
  [[nodiscard]] std::vector<series> result() const { return table_.result(); }

  // The eps_i of origin k, indexed like the state's columns (feed these to perturbation_force).
  [[nodiscard]] const std::vector<double>& signs(std::size_t k) const;
  [[nodiscard]] double amplitude() const { return amplitude_; }
  [[nodiscard]] std::uint64_t seed() const { return seed_; }
  [[nodiscard]] int axis() const { return table_.axis(); }

  [[nodiscard]] std::size_t origin_count() const { return table_.origin_count(); }
  [[nodiscard]] const std::vector<time_origin>& origins() const { return table_.origins(); }
  [[nodiscard]] const std::vector<series>& per_origin() const { return table_.per_origin(); }
  [[nodiscard]] std::size_t common_lags() const { return table_.common_lags(); }
  // per_origin() cut to the common grid (the input of fdt_data::from_series).
  [[nodiscard]] std::vector<series> per_origin_common() const { return table_.per_origin_common(); }
  [[nodiscard]] std::vector<double> lag_times() const { return table_.lag_times(); }
  [[nodiscard]] Eigen::MatrixXd realisations(std::size_t species) const { return table_.realisations(species); }
  // The table and every origin's signs (amplitude and seed are the constructor's).
  void save(archive& a, const std::string& key) const;
  void restore(const archive& a, const std::string& key);

 private:
  Eigen::RowVectorXd row(std::size_t k, const particle_state& s, const Eigen::ArrayXd& displacement) const;

  double amplitude_;
  std::uint64_t seed_;
  lag_table table_;
  std::vector<std::vector<double>> signs_;
};

static_assert(multi_origin_observable<response>);

}  // namespace edwards
