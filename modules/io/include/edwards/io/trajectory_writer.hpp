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
  // /observables/<name>/{step,time,value} with attributes unit, description, columns. Writing
  // the same name again replaces it.
  void write_series(const series& s);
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
  std::unique_ptr<impl> impl_;
};

// Observables stored in a file, in creation order; or one by name (io_error if missing).
std::vector<series> read_series(const std::string& path);
series read_series(const std::string& path, const std::string& name);
// A dataset written by write_dataset, as a matrix (a vector becomes one column).
Eigen::MatrixXd read_dataset(const std::string& path, const std::string& path_in_file);
// An attribute written by set_attribute or write_dataset.
parameter_value read_attribute(const std::string& path, const std::string& object_path, const std::string& name);

}  // namespace edwards::io
