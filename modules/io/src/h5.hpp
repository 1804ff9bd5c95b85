#pragma once
// Thin RAII layer over the HDF5 C API, private to the io module. Every failure becomes an
// io_error naming the file (from the id) and the object, with HDF5's own innermost message.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "edwards/io/io_error.hpp"

namespace edwards::io::h5 {

class handle {
 public:
  using closer = herr_t (*)(hid_t);
  handle() = default;
  handle(hid_t id, closer c) : id_(id), close_(c) {}
  handle(const handle&) = delete;
  handle& operator=(const handle&) = delete;
  handle(handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  handle& operator=(handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  // Closes and reports failure (a close can be where the last write hits the disk).
  [[nodiscard]] bool close() {
    const bool ok = id_ < 0 || !close_ || close_(id_) >= 0;
    id_ = -1;
    return ok;
  }
  [[nodiscard]] hid_t get() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: handles pass straight to the C API
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  closer close_ = nullptr;
};

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return H5T_NATIVE_UINT64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  else static_assert(!sizeof(T), "no HDF5 type for T");
}

// Silences HDF5's automatic error printing (the messages go into io_error instead).
void quiet();
std::string last_error();
std::string file_name(hid_t id);
std::string object_path(hid_t id);  // "/particles/all/position/value"
[[noreturn]] void fail(hid_t loc, const std::string& field, const std::string& what);

handle create_file(const std::string& path);  // truncates
handle open_file(const std::string& path, bool writable = false);
bool is_hdf5(const std::string& path);

bool exists(hid_t loc, const std::string& path);  // every component checked in turn
handle open_group(hid_t loc, const std::string& path);
handle require_group(hid_t loc, const std::string& path);  // creates intermediate groups
handle open_dataset(hid_t loc, const std::string& path);
void remove_if_exists(hid_t loc, const std::string& path);
std::vector<std::string> member_names(hid_t group);

// Attributes. A write replaces an existing attribute of the same name.
void write_attr(hid_t obj, const std::string& name, double v);
void write_attr(hid_t obj, const std::string& name, std::int64_t v);
void write_attr(hid_t obj, const std::string& name, std::uint64_t v);
void write_attr(hid_t obj, const std::string& name, int v);
void write_attr(hid_t obj, const std::string& name, const std::string& v);
void write_attr(hid_t obj, const std::string& name, const char* v);
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& v);
void write_attr(hid_t obj, const std::string& name, const std::vector<int>& v);
void write_attr(hid_t obj, const std::string& name, const std::vector<double>& v);

bool has_attr(hid_t obj, const std::string& name);
H5T_class_t attr_class(hid_t obj, const std::string& name);
std::vector<std::string> attr_names(hid_t obj);  // creation order when tracked
double read_attr_double(hid_t obj, const std::string& name);
std::int64_t read_attr_int(hid_t obj, const std::string& name);
std::uint64_t read_attr_uint(hid_t obj, const std::string& name);
std::string read_attr_string(hid_t obj, const std::string& name);
std::vector<std::string> read_attr_strings(hid_t obj, const std::string& name);
std::vector<double> read_attr_doubles(hid_t obj, const std::string& name);
std::vector<std::int64_t> read_attr_ints(hid_t obj, const std::string& name);

// Datasets, row-major as HDF5 stores them.
handle write_dataset(hid_t loc, const std::string& path, hid_t mem_type, const void* data,
                     const std::vector<hsize_t>& dims);
template <class T>
handle write_dataset(hid_t loc, const std::string& path, const T* data, const std::vector<hsize_t>& dims) {
  return write_dataset(loc, path, native_type<T>(), data, dims);
}
handle write_strings(hid_t loc, const std::string& path, const std::vector<std::string>& v);

// An extensible dataset [0, inner...] chunked by `chunk_rows` along the first axis.
handle create_extensible(hid_t loc, const std::string& path, hid_t file_type, const std::vector<hsize_t>& inner,
                         hsize_t chunk_rows);
// Appends one row (of inner shape) at the end of the first axis.
void append_row(hid_t dataset, hid_t mem_type, const void* data);

struct shape {
  std::vector<hsize_t> dims;
  H5T_class_t cls = H5T_NO_CLASS;
  [[nodiscard]] hsize_t elements() const;
};
shape dataset_shape(hid_t dataset);
// Reads `count` rows starting at row `first` (all rows of inner shape); all of it if count = -1.
void read_rows(hid_t dataset, hid_t mem_type, void* out, hsize_t first, hsize_t count);
std::vector<std::string> read_strings(hid_t dataset);

}  // namespace edwards::io::h5
