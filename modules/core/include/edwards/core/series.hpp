#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

namespace edwards {

// A recorded time series: the common currency between observables (which fill it), the analysis
// (which reads it without knowing where it came from) and the HDF5 writer (which stores it as
// an H5MD observable with step, time and value). values has one row per sample and one column
// per named column (e.g. one per species).
struct series {
  std::string name;
  std::string unit;         // dimension name understood by unit_system::to_si ("length", ...) or ""
  std::string description;  // one line, stored as an attribute
  std::vector<std::string> columns;
  std::vector<long long> step;
  std::vector<double> time;
  Eigen::MatrixXd values;   // rows = samples, cols = columns.size()

  [[nodiscard]] Eigen::Index samples() const { return static_cast<Eigen::Index>(time.size()); }

  void append(long long at_step, double at_time, const Eigen::Ref<const Eigen::RowVectorXd>& row) {
    if (values.cols() == 0) values.resize(0, row.size());
    const auto r = values.rows();
    values.conservativeResize(r + 1, row.size());
    values.row(r) = row;
    step.push_back(at_step);
    time.push_back(at_time);
  }
};

}  // namespace edwards
