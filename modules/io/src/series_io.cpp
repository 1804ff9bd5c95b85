// Reading back what trajectory_writer stores besides frames: observables, result datasets, attributes.
#include <fmt/format.h>

#include "edwards/io/trajectory_writer.hpp"
#include "records.hpp"

namespace edwards::io {

namespace {

using row_major_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr hsize_t max_elements = hsize_t{1} << 31;  // guards allocations against damaged extents

// Where series live: run time series, then the others (trajectory_writer.hpp).
const char* const series_groups[] = {"/observables/", "/results/series/"};

series read_one(hid_t f, const std::string& group, const std::string& name) {
  const std::string g = group + name;
  h5::handle grp = h5::open_group(f, g);
  h5::handle v = h5::open_dataset(f, g + "/value");
  const h5::shape vs = h5::dataset_shape(v);
  if (vs.dims.empty() || vs.dims.size() > 2 || vs.elements() > max_elements)
    h5::fail(f, g + "/value", "shape " + detail::shape_string(vs.dims) + "; accepted: [samples] or [samples, columns]");
  const auto n = static_cast<Eigen::Index>(vs.dims[0]);
  const auto cols = static_cast<Eigen::Index>(vs.dims.size() == 2 ? vs.dims[1] : 1);
  series s;
  s.name = name;
  const auto steps = detail::read_int64s(f, g + "/step", static_cast<std::size_t>(n));
  s.step.assign(steps.begin(), steps.end());
  s.time = detail::read_doubles(f, g + "/time", static_cast<std::size_t>(n));
  detail::check_shape(f, g + "/value", vs.dims.size() == 2 ? std::vector<long long>{n, cols} : std::vector<long long>{n},
                      false);
  row_major_matrix m(n, cols);
  h5::read_rows(v, H5T_NATIVE_DOUBLE, m.data(), 0, static_cast<hsize_t>(-1));
  s.values = m;
  if (h5::has_attr(grp, "dimension")) s.unit = h5::read_attr_string(grp, "dimension");
  else if (h5::has_attr(grp, "unit")) s.unit = h5::read_attr_string(grp, "unit");  // files before H5MD units
  if (h5::has_attr(grp, "description")) s.description = h5::read_attr_string(grp, "description");
  if (h5::has_attr(grp, "columns")) s.columns = h5::read_attr_strings(grp, "columns");
  if (!s.columns.empty() && static_cast<Eigen::Index>(s.columns.size()) != cols)
    h5::fail(f, g + "@columns", fmt::format("{} names for {} value columns; accepted: one per column", s.columns.size(), cols));
  return s;
}

}  // namespace

std::vector<series> read_series(const std::string& path) {
  h5::handle f = h5::open_file(path);
  std::vector<series> out;
  for (const std::string group : series_groups) {
    if (!h5::exists(f, group.substr(0, group.size() - 1))) continue;
    h5::handle g = h5::open_group(f, group.substr(0, group.size() - 1));
    for (const auto& name : h5::member_names(g)) out.push_back(read_one(f, group, name));
  }
  return out;
}

series read_series(const std::string& path, const std::string& name) {
  h5::handle f = h5::open_file(path);
  for (const std::string group : series_groups)
    if (h5::exists(f, group + name)) return read_one(f, group, name);
  h5::fail(f, "/observables/" + name, "missing series (in /observables and /results/series)");
}

Eigen::MatrixXd read_dataset(const std::string& path, const std::string& path_in_file) {
  h5::handle f = h5::open_file(path);
  h5::handle d = h5::open_dataset(f, path_in_file);
  const h5::shape s = h5::dataset_shape(d);
  if (s.dims.size() > 2 || s.elements() > max_elements || (s.cls != H5T_FLOAT && s.cls != H5T_INTEGER))
    h5::fail(f, path_in_file, "shape " + detail::shape_string(s.dims) + "; accepted: a numeric scalar, vector or matrix");
  const auto rows = static_cast<Eigen::Index>(s.dims.empty() ? 1 : s.dims[0]);
  const auto cols = static_cast<Eigen::Index>(s.dims.size() == 2 ? s.dims[1] : 1);
  row_major_matrix m(rows, cols);
  h5::read_rows(d, H5T_NATIVE_DOUBLE, m.data(), 0, static_cast<hsize_t>(-1));
  return m;
}

parameter_value read_attribute(const std::string& path, const std::string& object_path, const std::string& name) {
  h5::handle f = h5::open_file(path);
  if (!h5::exists(f, object_path)) h5::fail(f, object_path, "missing object");
  h5::handle obj(H5Oopen(f, object_path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) h5::fail(f, object_path, "cannot open object");
  switch (h5::attr_class(obj, name)) {
    case H5T_FLOAT: return h5::read_attr_double(obj, name);
    case H5T_INTEGER: return h5::read_attr_int(obj, name);
    case H5T_STRING: return h5::read_attr_string(obj, name);
    default: h5::fail(f, object_path + "@" + name, "unsupported attribute type; accepted: float, integer, string");
  }
}

double read_number(const std::string& path, const std::string& object_path, const std::string& name) {
  const auto v = read_attribute(path, object_path, name);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw io_error(path, object_path + "@" + name, "is text '" + std::get<std::string>(v) + "', expected a number");
}

}  // namespace edwards::io
