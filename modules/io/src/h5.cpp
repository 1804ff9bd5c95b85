#include "h5.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>

namespace edwards::io::h5 {

namespace {

herr_t collect_error(unsigned, const H5E_error2_t* e, void* out) {
  // Walked downward: the last description is the innermost, most specific one.
  if (e && e->desc) *static_cast<std::string*>(out) = e->desc;
  return 0;
}

handle string_type() {
  handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

handle creation_order_gcpl() {
  handle p(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_attr_creation_order(p, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  H5Pset_link_creation_order(p, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  return p;
}

std::string with_detail(const std::string& what) {
  const std::string d = last_error();
  return d.empty() ? what : what + " (HDF5: " + d + ")";
}

handle open_attr(hid_t obj, const std::string& name) {
  if (!has_attr(obj, name)) fail(obj, name, "missing attribute");
  handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail(obj, name, with_detail("cannot open attribute"));
  return a;
}

std::string attr_field(hid_t obj, const std::string& name) {
  const std::string path = object_path(obj);
  if (path == "?" || path == "/") return "/@" + name;
  return path + "@" + name;
}

hssize_t attr_points(hid_t a) {
  handle space(H5Aget_space(a), H5Sclose);
  return H5Sget_simple_extent_npoints(space);
}

void write_attr_raw(hid_t obj, const std::string& name, hid_t type, const void* data, hssize_t n, bool scalar) {
  if (has_attr(obj, name)) H5Adelete(obj, name.c_str());
  const hsize_t dims[1] = {static_cast<hsize_t>(n)};
  handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr), H5Sclose);
  handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || (n > 0 && H5Awrite(a, type, data) < 0))
    fail(obj, attr_field(obj, name), with_detail("cannot write attribute"));
}

// Reads a numeric attribute of any point count into T, after checking its class.
template <class T>
std::vector<T> read_attr_numbers(hid_t obj, const std::string& name, bool allow_float) {
  handle a = open_attr(obj, name);
  handle type(H5Aget_type(a), H5Tclose);
  const auto cls = H5Tget_class(type);
  if (cls != H5T_INTEGER && !(allow_float && cls == H5T_FLOAT))
    fail(obj, attr_field(obj, name), allow_float ? "expected a number" : "expected an integer");
  const auto n = attr_points(a);
  if (n < 0 || n > (1 << 20)) fail(obj, attr_field(obj, name), "unreadable attribute extent");
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n > 0 && H5Aread(a, native_type<T>(), out.data()) < 0)
    fail(obj, attr_field(obj, name), with_detail("cannot read attribute"));
  return out;
}

std::vector<std::string> read_string_buffer(hid_t obj_for_errors, const std::string& field, hid_t file_type,
                                            hid_t space, const auto& read) {
  if (H5Tget_class(file_type) != H5T_STRING) fail(obj_for_errors, field, "expected a string");
  const auto n = H5Sget_simple_extent_npoints(space);
  if (n < 0 || n > (1 << 24)) fail(obj_for_errors, field, "unreadable string extent");
  std::vector<std::string> out(static_cast<std::size_t>(n));
  if (n == 0) return out;
  const htri_t variable = H5Tis_variable_str(file_type);
  if (variable < 0) fail(obj_for_errors, field, with_detail("unreadable string type"));
  if (variable) {
    handle mem = string_type();
    H5Tset_cset(mem, H5Tget_cset(file_type));
    std::vector<char*> ptrs(static_cast<std::size_t>(n), nullptr);
    if (read(mem.get(), ptrs.data()) < 0) fail(obj_for_errors, field, with_detail("cannot read strings"));
    for (std::size_t i = 0; i < ptrs.size(); ++i)
      if (ptrs[i]) out[i] = ptrs[i];
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, ptrs.data());
  } else {
    const std::size_t size = H5Tget_size(file_type);
    if (size == 0 || size > (1 << 20) || size * static_cast<std::size_t>(n) > (std::size_t{1} << 28))
      fail(obj_for_errors, field, "unreadable string size");
    handle mem(H5Tcopy(file_type), H5Tclose);
    std::vector<char> buf(size * static_cast<std::size_t>(n), '\0');
    if (read(mem.get(), buf.data()) < 0) fail(obj_for_errors, field, with_detail("cannot read strings"));
    for (std::size_t i = 0; i < out.size(); ++i) {
      std::string s(buf.data() + i * size, size);
      s = s.substr(0, s.find('\0'));
      while (!s.empty() && s.back() == ' ') s.pop_back();
      out[i] = s;
    }
  }
  return out;
}

}  // namespace

void quiet() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

std::string last_error() {
  std::string out;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &out);
  H5Eclear2(H5E_DEFAULT);
  return out;
}

std::string object_path(hid_t id) {
  char buf[1024];
  const auto n = H5Iget_name(id, buf, sizeof buf);
  if (n <= 0) return "?";
  return std::string(buf, static_cast<std::size_t>(std::min<ssize_t>(n, sizeof buf - 1)));
}

std::string file_name(hid_t id) {
  const auto n = H5Fget_name(id, nullptr, 0);
  if (n <= 0) return "<hdf5>";
  std::string s(static_cast<std::size_t>(n) + 1, '\0');
  H5Fget_name(id, s.data(), s.size());
  s.resize(static_cast<std::size_t>(n));
  return s;
}

void fail(hid_t loc, const std::string& field, const std::string& what) {
  throw io_error(file_name(loc), field, what);
}

namespace {
handle file_access() {
  handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Some file systems refuse locks; ignoring that keeps files writable there.
  H5Pset_file_locking(fapl, true, true);
  return fapl;
}
}  // namespace

handle create_file(const std::string& path) {
  quiet();
  handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_attr_creation_order(fcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  H5Pset_link_creation_order(fcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  handle fapl = file_access();
  handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose);
  if (!f.valid()) throw io_error(path, "file", with_detail("cannot create HDF5 file"));
  return f;
}

bool is_hdf5(const std::string& path) {
  quiet();
  const htri_t r = H5Fis_hdf5(path.c_str());
  H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

handle open_file(const std::string& path, bool writable) {
  quiet();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw io_error(path, "file", "no such file");
  if (!is_hdf5(path)) throw io_error(path, "file", "not an HDF5 file (no HDF5 signature found)");
  handle fapl = file_access();
  handle f(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl), H5Fclose);
  if (!f.valid()) throw io_error(path, "file", with_detail("cannot open HDF5 file (truncated or damaged?)"));
  return f;
}

bool exists(hid_t loc, const std::string& path) {
  std::size_t pos = path.front() == '/' ? 1 : 0;
  if (path == "/") return true;
  while (true) {
    const auto next = path.find('/', pos);
    const std::string prefix = path.substr(0, next);
    if (H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return H5Oexists_by_name(loc, path.c_str(), H5P_DEFAULT) > 0;
}

handle open_group(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) fail(loc, path, "missing group");
  H5O_info_t info;
  if (H5Oget_info_by_name(loc, path.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_GROUP)
    fail(loc, path, "expected a group");
  handle g(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail(loc, path, with_detail("cannot open group"));
  return g;
}

handle require_group(hid_t loc, const std::string& path) {
  if (exists(loc, path)) return open_group(loc, path);
  handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  handle gcpl = creation_order_gcpl();
  handle g(H5Gcreate2(loc, path.c_str(), lcpl, gcpl, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail(loc, path, with_detail("cannot create group"));
  return g;
}

handle open_dataset(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) fail(loc, path, "missing dataset");
  H5O_info_t info;
  if (H5Oget_info_by_name(loc, path.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_DATASET)
    fail(loc, path, "expected a dataset");
  handle d(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail(loc, path, with_detail("cannot open dataset"));
  return d;
}

void remove_if_exists(hid_t loc, const std::string& path) {
  if (exists(loc, path) && H5Ldelete(loc, path.c_str(), H5P_DEFAULT) < 0)
    fail(loc, path, with_detail("cannot replace"));
}

namespace {
herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}
herr_t collect_attr(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> member_names(hid_t group) {
  std::vector<std::string> out;
  hsize_t idx = 0;
  if (H5Literate(group, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_link, &out) < 0) {
    H5Eclear2(H5E_DEFAULT);
    out.clear();
    idx = 0;
    if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link, &out) < 0)
      fail(group, object_path(group), with_detail("cannot list members"));
  }
  return out;
}

std::vector<std::string> attr_names(hid_t obj) {
  std::vector<std::string> out;
  hsize_t idx = 0;
  if (H5Aiterate2(obj, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_attr, &out) < 0) {
    H5Eclear2(H5E_DEFAULT);
    out.clear();
    idx = 0;
    if (H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr, &out) < 0)
      fail(obj, object_path(obj), with_detail("cannot list attributes"));
  }
  return out;
}

void write_attr(hid_t obj, const std::string& name, double v) { write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, &v, 1, true); }
void write_attr(hid_t obj, const std::string& name, std::int64_t v) { write_attr_raw(obj, name, H5T_NATIVE_INT64, &v, 1, true); }
void write_attr(hid_t obj, const std::string& name, std::uint64_t v) { write_attr_raw(obj, name, H5T_NATIVE_UINT64, &v, 1, true); }
void write_attr(hid_t obj, const std::string& name, int v) { write_attr_raw(obj, name, H5T_NATIVE_INT, &v, 1, true); }
void write_attr(hid_t obj, const std::string& name, const char* v) { write_attr(obj, name, std::string(v)); }
void write_attr(hid_t obj, const std::string& name, const std::string& v) {
  handle t = string_type();
  const char* p = v.c_str();
  write_attr_raw(obj, name, t, &p, 1, true);
}
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& v) {
  handle t = string_type();
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  write_attr_raw(obj, name, t, p.data(), static_cast<hssize_t>(p.size()), false);
}
void write_attr(hid_t obj, const std::string& name, const std::vector<int>& v) {
  write_attr_raw(obj, name, H5T_NATIVE_INT, v.data(), static_cast<hssize_t>(v.size()), false);
}
void write_attr(hid_t obj, const std::string& name, const std::vector<double>& v) {
  write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, v.data(), static_cast<hssize_t>(v.size()), false);
}

bool has_attr(hid_t obj, const std::string& name) {
  const htri_t r = H5Aexists(obj, name.c_str());
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

H5T_class_t attr_class(hid_t obj, const std::string& name) {
  handle a = open_attr(obj, name);
  handle type(H5Aget_type(a), H5Tclose);
  return H5Tget_class(type);
}

double read_attr_double(hid_t obj, const std::string& name) {
  const auto v = read_attr_numbers<double>(obj, name, true);
  if (v.size() != 1) fail(obj, attr_field(obj, name), "expected one value, found " + std::to_string(v.size()));
  return v[0];
}
std::int64_t read_attr_int(hid_t obj, const std::string& name) {
  const auto v = read_attr_numbers<std::int64_t>(obj, name, false);
  if (v.size() != 1) fail(obj, attr_field(obj, name), "expected one value, found " + std::to_string(v.size()));
  return v[0];
}
std::uint64_t read_attr_uint(hid_t obj, const std::string& name) {
  const auto v = read_attr_numbers<std::uint64_t>(obj, name, false);
  if (v.size() != 1) fail(obj, attr_field(obj, name), "expected one value, found " + std::to_string(v.size()));
  return v[0];
}
std::vector<double> read_attr_doubles(hid_t obj, const std::string& name) {
  return read_attr_numbers<double>(obj, name, true);
}
std::vector<std::int64_t> read_attr_ints(hid_t obj, const std::string& name) {
  return read_attr_numbers<std::int64_t>(obj, name, false);
}

std::vector<std::string> read_attr_strings(hid_t obj, const std::string& name) {
  handle a = open_attr(obj, name);
  handle type(H5Aget_type(a), H5Tclose);
  handle space(H5Aget_space(a), H5Sclose);
  return read_string_buffer(obj, attr_field(obj, name), type, space,
                            [&](hid_t mem, void* buf) { return H5Aread(a, mem, buf); });
}

std::string read_attr_string(hid_t obj, const std::string& name) {
  const auto v = read_attr_strings(obj, name);
  if (v.size() != 1) fail(obj, attr_field(obj, name), "expected one string, found " + std::to_string(v.size()));
  return v[0];
}

handle write_dataset(hid_t loc, const std::string& path, hid_t mem_type, const void* data,
                     const std::vector<hsize_t>& dims) {
  remove_if_exists(loc, path);
  handle space(dims.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
               H5Sclose);
  handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  handle d(H5Dcreate2(loc, path.c_str(), mem_type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail(loc, path, with_detail("cannot create dataset"));
  hsize_t n = 1;
  for (auto k : dims) n *= k;
  if (n > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(loc, path, with_detail("cannot write dataset"));
  return d;
}

handle write_strings(hid_t loc, const std::string& path, const std::vector<std::string>& v) {
  handle t = string_type();
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  return write_dataset(loc, path, t, p.data(), {static_cast<hsize_t>(p.size())});
}

handle create_extensible(hid_t loc, const std::string& path, hid_t file_type, const std::vector<hsize_t>& inner,
                         hsize_t chunk_rows) {
  remove_if_exists(loc, path);
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (auto k : inner) {
    dims.push_back(k);
    maxdims.push_back(k);
    chunk.push_back(std::max<hsize_t>(k, 1));
  }
  handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  handle d(H5Dcreate2(loc, path.c_str(), file_type, space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) fail(loc, path, with_detail("cannot create extensible dataset"));
  return d;
}

void append_row(hid_t dataset, hid_t mem_type, const void* data) {
  shape s = dataset_shape(dataset);
  std::vector<hsize_t> grown = s.dims;
  grown[0] += 1;
  if (H5Dset_extent(dataset, grown.data()) < 0) fail(dataset, object_path(dataset), with_detail("cannot extend"));
  handle file_space(H5Dget_space(dataset), H5Sclose);
  std::vector<hsize_t> start(s.dims.size(), 0), count = s.dims;
  start[0] = s.dims[0];
  count[0] = 1;
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(dataset, mem_type, mem_space, file_space, H5P_DEFAULT, data) < 0)
    fail(dataset, object_path(dataset), with_detail("cannot append"));
}

hsize_t shape::elements() const {
  hsize_t n = 1;
  for (auto k : dims) {
    if (k != 0 && n > std::numeric_limits<hsize_t>::max() / k) return std::numeric_limits<hsize_t>::max();
    n *= k;
  }
  return n;
}

shape dataset_shape(hid_t dataset) {
  shape s;
  handle space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0 || rank > 32) fail(dataset, object_path(dataset), with_detail("unreadable dataspace"));
  s.dims.resize(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, s.dims.data(), nullptr);
  handle type(H5Dget_type(dataset), H5Tclose);
  s.cls = H5Tget_class(type);
  return s;
}

void read_rows(hid_t dataset, hid_t mem_type, void* out, hsize_t first, hsize_t count) {
  const shape s = dataset_shape(dataset);
  if (s.elements() == 0) return;
  if (s.dims.empty() || count == static_cast<hsize_t>(-1)) {
    if (H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
      fail(dataset, object_path(dataset), with_detail("cannot read"));
    return;
  }
  handle file_space(H5Dget_space(dataset), H5Sclose);
  std::vector<hsize_t> start(s.dims.size(), 0), cnt = s.dims;
  start[0] = first;
  cnt[0] = count;
  if (H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr) < 0)
    fail(dataset, object_path(dataset), with_detail("bad selection"));
  handle mem_space(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr), H5Sclose);
  if (H5Dread(dataset, mem_type, mem_space, file_space, H5P_DEFAULT, out) < 0)
    fail(dataset, object_path(dataset), with_detail("cannot read"));
}

std::vector<std::string> read_strings(hid_t dataset) {
  handle type(H5Dget_type(dataset), H5Tclose);
  handle space(H5Dget_space(dataset), H5Sclose);
  return read_string_buffer(dataset, object_path(dataset), type, space,
                            [&](hid_t mem, void* buf) { return H5Dread(dataset, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
}

}  // namespace edwards::io::h5
