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

}  // namespace edwards
