#pragma once
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "edwards/core/series.hpp"

namespace edwards {

inline series renamed(series s, const std::string& prefix) {
  s.name = prefix + s.name;
  return s;
}

inline const series& find_series(const std::vector<series>& all, const std::string& name) {
  for (const auto& s : all)
    if (s.name == name) return s;
  throw std::logic_error("observable series '" + name + "' missing");
}

inline Eigen::Index column_index(const series& s, const std::string& name) {
  for (std::size_t k = 0; k < s.columns.size(); ++k)
    if (s.columns[k] == name) return static_cast<Eigen::Index>(k);
  throw std::logic_error("column '" + name + "' missing in series " + s.name);
}

// Mean and standard deviation of one column over the samples after the first `skip_fraction`.
inline std::pair<double, double> column_mean(const series& s, Eigen::Index column, double skip_fraction) {
  const auto n = s.samples();
  const auto first = static_cast<Eigen::Index>(std::floor(skip_fraction * static_cast<double>(n)));
  if (n - first <= 0) return {0.0, 0.0};
  const Eigen::VectorXd v = s.values.col(column).tail(n - first);
  const double mean = v.mean();
  const double sd =
      v.size() > 1 ? std::sqrt((v.array() - mean).square().sum() / static_cast<double>(v.size() - 1)) : 0.0;
  return {mean, sd};
}

// The error of column_mean's mean by batch means (samples along a run are correlated): the
// samples after the skip in `batches` consecutive blocks, the scatter of the block means over
// sqrt(batches). NaN with fewer than one sample per block.
// The same for a plain run of samples v, all of them.
inline double batch_mean_error(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Index batches = 10) {
  const Eigen::Index size = v.size() / batches;
  if (size <= 0 || batches < 2) return std::nan("");
  Eigen::VectorXd block(batches);
  for (Eigen::Index b = 0; b < batches; ++b) block(b) = v.segment(b * size, size).mean();
  const double mean = block.mean();
  return std::sqrt((block.array() - mean).square().sum() / static_cast<double>(batches - 1) / static_cast<double>(batches));
}

inline double batch_mean_error(const series& s, Eigen::Index column, double skip_fraction, Eigen::Index batches = 10) {
  const auto n = s.samples();
  const auto first = static_cast<Eigen::Index>(std::floor(skip_fraction * static_cast<double>(n)));
  return batch_mean_error(s.values.col(column).segment(first, n - first), batches);
}

}  // namespace edwards
