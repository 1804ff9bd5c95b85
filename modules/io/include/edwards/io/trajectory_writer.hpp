#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "edwards/core/series.hpp"
#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/io/io_error.hpp"
#include "edwards/io/run_metadata.hpp"

namespace edwards::io {

using attribute_list = std::vector<std::pair<std::string, parameter_value>>;

// An H5MD file growing frame by frame. The file is created (truncated) by the constructor with
// the metadata; each append adds one frame to extensible, chunked datasets and flushes, so the
// file stays readable if the process is killed between calls. The first append fixes N, the
// species table and the time-independent per-grain data; later appends must have the same N.
class trajectory_writer {
 public:
  explicit trajectory_writer(const std::string& path, const run_metadata& meta, std::string group = "all");
  ~trajectory_writer();
  trajectory_writer(trajectory_writer&&) noexcept;
  trajectory_writer& operator=(trajectory_writer&&) noexcept;

  void append(const particle_state& s, const lees_edwards_box& box, std::uint64_t step, double time);
  // A time series of the run (step and time are the run's clock, e.g. the energy every sample):
  // /observables/<name>/{step,time,value} with attributes dimension, description, columns.
  // Writing the same name again replaces it.
  void write_series(const series& s);
  // Any other series (indexed by lag, bin, trajectory, ...; end-of-run results of a few rows):
  // the same layout under /results/series/<name>. H5MD readers take /observables/<name>/value[k]
  // as frame k's value (MDAnalysis fails on a file whose observable has fewer rows than frames),
  // so only run time series go there.
  void write_result_series(const series& s);
  // A result dataset at any path (intermediate groups made), with attributes. A matrix is stored
  // [rows, cols] as printed (row-major on disk); a vector as [n].
  void write_dataset(const std::string& path_in_file, const Eigen::MatrixXd& m, const attribute_list& attrs = {});
  void write_dataset(const std::string& path_in_file, const std::vector<double>& v, const attribute_list& attrs = {});
  // A scalar attribute on a group or dataset (a missing object is created as a group).
  void set_attribute(const std::string& object_path, const std::string& name, const parameter_value& value);
  void flush();
  // Closes the file, reporting any failure (the destructor closes silently).
  void close();

  [[nodiscard]] const std::string& path() const;
  [[nodiscard]] int frames() const;

 private:
  struct impl;
  void write_series_at(const std::string& group, const series& s);
  std::unique_ptr<impl> impl_;
};

// Series stored in a file: /observables then /results/series, each in creation order; or one by
// name, looked up in /observables, then /results/series (io_error if in neither). Files written
// before /results/series existed have every series in /observables and read the same way.
std::vector<series> read_series(const std::string& path);
series read_series(const std::string& path, const std::string& name);
// A dataset written by write_dataset, as a matrix (a vector becomes one column).
Eigen::MatrixXd read_dataset(const std::string& path, const std::string& path_in_file);
// An attribute written by set_attribute or write_dataset.
parameter_value read_attribute(const std::string& path, const std::string& object_path, const std::string& name);
// The same for a numeric attribute (float or integer), as a double; io_error if it is text.
double read_number(const std::string& path, const std::string& object_path, const std::string& name);

}  // namespace edwards::io
