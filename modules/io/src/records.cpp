#include "records.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>

namespace edwards::io::detail {

namespace {

std::string default_author() {
  const char* user = std::getenv("USER");
  return user && *user ? user : "unknown";
}

void write_units(hid_t obj, const run_metadata& m) {
  h5::write_attr(obj, "length_unit", m.length_unit_name);
  h5::write_attr(obj, "length_unit_m", m.units.length_m);
  h5::write_attr(obj, "shear_modulus_pa", m.units.shear_modulus_pa);
  h5::write_attr(obj, "density_kg_m3", m.units.density_kg_m3);
}

template <class T, class F>
void read_optional(hid_t obj, const std::string& name, T& out, F read) {
  if (h5::has_attr(obj, name)) out = read(obj, name);
}

}  // namespace

void write_metadata(hid_t file, const run_metadata& m) {
  {
    std::set<std::string> seen;
    for (const auto& [name, value] : m.parameters)
      if (name.empty() || !seen.insert(name).second)
        throw std::invalid_argument("run_metadata.parameters: name '" + name +
                                    "' is empty or repeated; accepted: unique non-empty names");
  }
  const std::string created = m.creation_time.empty() ? run_metadata::now_utc() : m.creation_time;
  h5::write_attr(file, "program", m.program);
  h5::write_attr(file, "subcommand", m.subcommand);
  h5::write_attr(file, "command_line", m.command_line);
  h5::write_attr(file, "seed", m.seed);
  h5::write_attr(file, "code_version", m.code_version);
  h5::write_attr(file, "creation_time", created);
  write_units(file, m);

  h5::handle h5md = h5::require_group(file, "/h5md");
  h5::write_attr(h5md, "version", std::vector<int>{1, 1});
  h5::handle author = h5::require_group(file, "/h5md/author");
  h5::write_attr(author, "name", m.author.empty() ? default_author() : m.author);
  h5::handle creator = h5::require_group(file, "/h5md/creator");
  h5::write_attr(creator, "name", "edwards");
  h5::write_attr(creator, "version", m.code_version);
  h5::handle units = h5::require_group(file, "/h5md/modules/units");
  h5::write_attr(units, "version", std::vector<int>{1, 0});
  // Every quantity is in reduced units, so no dataset carries an H5MD unit attribute (which
  // must be an SI expression); the system and its SI scale are stated here once.
  h5::write_attr(units, "system", "reduced (G = 1, rho = 1, length unit below)");
  h5::write_attr(units, "note",
                 "datasets carry no unit attribute: every value is in these reduced units (lengths in R_u, "
                 "stresses in G, densities in rho, times in R_u sqrt(rho / G)); observables name their "
                 "dimension in a 'dimension' attribute; SI = value x the *_m, *_pa, *_kg_m3, *_s scales here");
  write_units(units, m);
  h5::write_attr(units, "time_unit_s", m.units.time_s());

  h5::handle params = h5::require_group(file, "/parameters");
  for (const auto& p : m.parameters)  // no structured binding: clang 14 cannot capture one
    std::visit([&](const auto& v) { h5::write_attr(params, p.first, v); }, p.second);
  // The seed also among the parameters, where a reader looking for what made the run looks
  // (the root attribute stays: older readers use it). Read back from the root alone.
  if (!h5::has_attr(params, "seed")) h5::write_attr(params, "seed", m.seed);
}

run_metadata read_metadata(hid_t file) {
  run_metadata m;
  m.code_version.clear();
  read_optional(file, "program", m.program, h5::read_attr_string);
  read_optional(file, "subcommand", m.subcommand, h5::read_attr_string);
  read_optional(file, "command_line", m.command_line, h5::read_attr_string);
  read_optional(file, "seed", m.seed, h5::read_attr_uint);
  read_optional(file, "code_version", m.code_version, h5::read_attr_string);
  read_optional(file, "creation_time", m.creation_time, h5::read_attr_string);
  read_optional(file, "length_unit", m.length_unit_name, h5::read_attr_string);
  read_optional(file, "length_unit_m", m.units.length_m, h5::read_attr_double);
  read_optional(file, "shear_modulus_pa", m.units.shear_modulus_pa, h5::read_attr_double);
  read_optional(file, "density_kg_m3", m.units.density_kg_m3, h5::read_attr_double);
  if (h5::exists(file, "/h5md/author")) {
    h5::handle author = h5::open_group(file, "/h5md/author");
    read_optional(author, "name", m.author, h5::read_attr_string);
  }
  if (m.code_version.empty() && h5::exists(file, "/h5md/creator")) {
    h5::handle creator = h5::open_group(file, "/h5md/creator");
    read_optional(creator, "version", m.code_version, h5::read_attr_string);
  }
  if (h5::exists(file, "/parameters")) {
    h5::handle params = h5::open_group(file, "/parameters");
    for (const auto& name : h5::attr_names(params)) {
      if (name == "seed") continue;  // written from m.seed (above), read from the root
      switch (h5::attr_class(params, name)) {
        case H5T_FLOAT: m.parameters.emplace_back(name, h5::read_attr_double(params, name)); break;
        case H5T_INTEGER: m.parameters.emplace_back(name, h5::read_attr_int(params, name)); break;
        case H5T_STRING: m.parameters.emplace_back(name, h5::read_attr_string(params, name)); break;
        default:
          h5::fail(file, "/parameters@" + name, "unsupported attribute type; accepted: float, integer, string");
      }
    }
  }
  return m;
}

double yz_tilt(const lees_edwards_box& box) {
  const double d = box.offset();
  return d > 0.5 * box.length() ? d - box.length() : d;
}

void write_species(hid_t loc, const std::string& group, const std::vector<species>& table) {
  std::vector<std::string> names;
  std::vector<double> radius, mass, inertia;
  for (const auto& s : table) {
    names.push_back(s.name);
    radius.push_back(s.radius);
    mass.push_back(s.mass);
    inertia.push_back(s.inertia);
  }
  h5::handle g = h5::require_group(loc, group);
  const std::vector<hsize_t> dims{table.size()};
  h5::write_strings(g, "names", names);
  h5::write_dataset(g, "radius", radius.data(), dims);
  h5::write_dataset(g, "mass", mass.data(), dims);
  h5::write_dataset(g, "inertia", inertia.data(), dims);
}

std::vector<species> read_species(hid_t loc, const std::string& group) {
  h5::handle g = h5::open_group(loc, group);
  h5::handle names_ds = h5::open_dataset(loc, group + "/names");
  const h5::shape s = h5::dataset_shape(names_ds);
  if (s.dims.size() != 1 || s.dims[0] == 0 || s.dims[0] > 100000)
    h5::fail(loc, group + "/names", "shape " + shape_string(s.dims) + "; accepted: [n] with 1 <= n <= 100000");
  const std::vector<std::string> names = h5::read_strings(names_ds);
  const std::size_t n = names.size();
  const auto radius = read_doubles(loc, group + "/radius", n);
  const auto mass = read_doubles(loc, group + "/mass", n);
  const auto inertia = read_doubles(loc, group + "/inertia", n);
  std::vector<species> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = {names[k], radius[k], mass[k], inertia[k]};
  return out;
}

void write_coords(hid_t loc, const std::string& path, const coords& x) {
  // A column-major 3 x N matrix is, byte for byte, a row-major [N, 3] array.
  h5::write_dataset(loc, path, x.data(), {static_cast<hsize_t>(x.cols()), 3});
}

void write_images(hid_t loc, const std::string& path, const images& im) {
  h5::write_dataset(loc, path, H5T_NATIVE_INT, im.data(), {static_cast<hsize_t>(im.cols()), 3});
}

std::string shape_string(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t k = 0; k < dims.size(); ++k) s += (k ? ", " : "") + std::to_string(dims[k]);
  return s + "]";
}

h5::shape check_shape(hid_t loc, const std::string& path, const std::vector<long long>& expected, bool integer) {
  h5::handle d = h5::open_dataset(loc, path);
  h5::shape s = h5::dataset_shape(d);
  bool ok = s.dims.size() == expected.size();
  for (std::size_t k = 0; ok && k < expected.size(); ++k)
    ok = expected[k] < 0 || s.dims[k] == static_cast<hsize_t>(expected[k]);
  if (!ok) {
    std::string want = "[";
    for (std::size_t k = 0; k < expected.size(); ++k)
      want += (k ? ", " : "") + (expected[k] < 0 ? std::string("any") : std::to_string(expected[k]));
    h5::fail(loc, path, "shape " + shape_string(s.dims) + " does not match the accepted " + want + "]");
  }
  if (integer ? s.cls != H5T_INTEGER : (s.cls != H5T_FLOAT && s.cls != H5T_INTEGER))
    h5::fail(loc, path, integer ? "type is not an integer type" : "type is not a numeric type");
  return s;
}

namespace {
template <class T>
std::vector<T> read_1d(hid_t loc, const std::string& path, std::size_t n, bool integer) {
  check_shape(loc, path, {static_cast<long long>(n)}, integer);
  h5::handle d = h5::open_dataset(loc, path);
  std::vector<T> out(n);
  h5::read_rows(d, h5::native_type<T>(), out.data(), 0, static_cast<hsize_t>(-1));
  return out;
}
}  // namespace

std::vector<double> read_doubles(hid_t loc, const std::string& path, std::size_t n) {
  return read_1d<double>(loc, path, n, false);
}
std::vector<std::int64_t> read_int64s(hid_t loc, const std::string& path, std::size_t n) {
  return read_1d<std::int64_t>(loc, path, n, true);
}
std::vector<std::int32_t> read_int32s(hid_t loc, const std::string& path, std::size_t n) {
  return read_1d<std::int32_t>(loc, path, n, true);
}

coords read_coords(hid_t loc, const std::string& path, Eigen::Index n) {
  check_shape(loc, path, {static_cast<long long>(n), 3}, false);
  h5::handle d = h5::open_dataset(loc, path);
  coords x(3, n);
  h5::read_rows(d, H5T_NATIVE_DOUBLE, x.data(), 0, static_cast<hsize_t>(-1));
  return x;
}

images read_images(hid_t loc, const std::string& path, Eigen::Index n) {
  check_shape(loc, path, {static_cast<long long>(n), 3}, true);
  h5::handle d = h5::open_dataset(loc, path);
  images im(3, n);
  h5::read_rows(d, H5T_NATIVE_INT, im.data(), 0, static_cast<hsize_t>(-1));
  return im;
}

void commit_file(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw io_error(tmp, "file", std::string("fsync failed: ") + std::strerror(err));
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw io_error(path, "file", std::string("rename from ") + tmp + " failed: " + std::strerror(errno));
  // The rename itself is durable only once the directory is synced.
  auto dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace edwards::io::detail
