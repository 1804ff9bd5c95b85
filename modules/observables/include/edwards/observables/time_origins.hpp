#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/core/series.hpp"
#include "edwards/observables/archive.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// When a time origin t_w was taken.
struct time_origin {
  std::uint64_t step = 0;
  double time = 0.0;
};

// The bookkeeping shared by the two-time observables (MSD, response): a list of time origins,
// each with the unwrapped coordinates it compares against, and per origin one series on a
// common lag grid t - t_w = 0, n, 2n, ... steps (n = sample_interval), one column per species.
// Row k of every origin's series is lag k n, so the origins line up as realisations.
//
// A sample off an origin's grid is ignored for that origin; one already recorded (the sample at
// the origin itself) too; an origin is full after max_lags rows (0 = no limit). Skipping a grid
// point would misalign the rows, so it throws std::logic_error. Grains must keep their order
// (the ids are compared) while an origin is open.
class lag_table {
 public:
  // Computes one row (one value per species) from the displacement of every grain since origin k.
  using row_function = std::function<Eigen::RowVectorXd(std::size_t k, const Eigen::ArrayXd& displacement)>;

  lag_table(std::string name, std::string unit, std::string description, int axis,
            std::uint64_t sample_interval, std::size_t max_lags);

  // Takes obs as a new origin and records its lag-0 row; returns the origin's index.
  std::size_t add_origin(const observation& obs, const row_function& row);
  // Records a row for every origin due one at obs.
  void record(const observation& obs, const row_function& row);
  void reset();

  [[nodiscard]] int axis() const { return axis_; }
  [[nodiscard]] std::uint64_t sample_interval() const { return interval_; }
  [[nodiscard]] std::size_t max_lags() const { return max_lags_; }
  [[nodiscard]] std::size_t origin_count() const { return origins_.size(); }
  [[nodiscard]] const std::vector<time_origin>& origins() const { return origins_; }
  // One series per origin: step and time hold the lag t - t_w, values [lag][species].
  [[nodiscard]] const std::vector<series>& per_origin() const { return records_; }
  // Lags recorded by every origin (the shortest origin's length).
  [[nodiscard]] std::size_t common_lags() const;
  // per_origin() cut to the common grid: equal lengths, as fdt_data::from_series wants them.
  [[nodiscard]] std::vector<series> per_origin_common() const;
  // Lag times of the common grid (those of origin 0).
  [[nodiscard]] std::vector<double> lag_times() const;
  // One species' values as a matrix [origin][lag] on the common grid.
  [[nodiscard]] Eigen::MatrixXd realisations(std::size_t species) const;
  // The mean over origins on the common grid (named `name`), then every origin's series
  // (named name_origin_<k>).
  [[nodiscard]] std::vector<series> result() const;
  [[nodiscard]] const std::string& name() const { return name_; }
  // Origins, their ids and reference coordinates, and every origin's rows. restore refuses an
  // archive of another name, axis or interval (another table's).
  void save(archive& a, const std::string& key) const;
  void restore(const archive& a, const std::string& key);

 private:
  std::string name_, unit_, description_;
  int axis_;
  std::uint64_t interval_;
  std::size_t max_lags_;
  std::vector<std::string> columns_;
  std::vector<time_origin> origins_;
  std::vector<std::vector<std::int64_t>> ids_;
  std::vector<Eigen::ArrayXd> reference_;
  std::vector<series> records_;
};

}  // namespace edwards
