#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/observables/observable.hpp"
#include "edwards/observables/time_origins.hpp"

namespace edwards {

// Mean-square displacement per species along one axis, for many time origins t_w:
//   B_s(t, t_w) = < (x_i(t) - x_i(t_w))^2 >_{i in s}
// from unwrapped positions (x + image L). Axis 0 (x, vorticity, no mean flow; the default) or
// 2 (z); y is refused, see unwrapped_coordinate. Origins and the lag grid: see lag_table.
class msd {
 public:
  explicit msd(std::uint64_t sample_interval = 1, std::size_t max_lags = 0, int axis = 0);

  // Takes the current state as a new origin (records B = 0 at lag 0); returns its index.
  std::size_t add_origin(const observation& obs);
  void sample(const observation& obs);
  void reset() { table_.reset(); }
  [[nodiscard]] std::string name() const { return "msd"; }
  // "msd" (mean over origins on the common grid), then "msd_origin_<k>" for every origin.
  [[nodiscard]] std::vector<series> result() const { return table_.result(); }

  [[nodiscard]] std::size_t origin_count() const { return table_.origin_count(); }
  [[nodiscard]] const std::vector<time_origin>& origins() const { return table_.origins(); }
  // Per origin: rows = lags (step, time = t - t_w), columns = species.
  [[nodiscard]] const std::vector<series>& per_origin() const { return table_.per_origin(); }
  [[nodiscard]] std::size_t common_lags() const { return table_.common_lags(); }
  // per_origin() cut to the common grid (the input of fdt_data::from_series).
  [[nodiscard]] std::vector<series> per_origin_common() const { return table_.per_origin_common(); }
  [[nodiscard]] std::vector<double> lag_times() const { return table_.lag_times(); }
  // B_s as [origin][lag] on the common grid: the realisations for the FDT analysis.
  [[nodiscard]] Eigen::MatrixXd realisations(std::size_t species) const { return table_.realisations(species); }
  [[nodiscard]] int axis() const { return table_.axis(); }
  void save(archive& a, const std::string& key) const { table_.save(a, key); }
  void restore(const archive& a, const std::string& key) { table_.restore(a, key); }

 private:
  lag_table table_;
};

static_assert(multi_origin_observable<msd>);

}  // namespace edwards
