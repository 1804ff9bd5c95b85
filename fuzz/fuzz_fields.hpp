#pragma once
// Structured HDF5 fuzzing: the input is a recipe of damage (rewrite a dataset with another shape,
// type or values, change one element, delete a dataset or group, rewrite an attribute) applied to
// a valid file through the HDF5 API, so the fuzzer explores our readers' checks rather than the
// HDF5 library's own file-format parser.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_file.hpp"
#include "h5.hpp"

namespace fuzz_fields {

namespace h5 = edwards::io::h5;

struct targets {
  std::vector<std::string> datasets;
  std::vector<std::string> groups;
  std::vector<std::pair<std::string, std::string>> attributes;  // object path, attribute name
};

inline double number(FuzzedDataProvider& p) {
  switch (p.ConsumeIntegralInRange<int>(0, 8)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return 0.0;
    case 4: return -1.0;
    case 5: return p.ConsumeFloatingPoint<double>();
    case 6: return p.ConsumeFloatingPointInRange<double>(-20.0, 20.0);
    case 7: return std::numeric_limits<double>::denorm_min();
    default: return static_cast<double>(p.ConsumeIntegralInRange<int>(-3, 12));
  }
}

template <class T>
const T& pick(FuzzedDataProvider& p, const std::vector<T>& v) {
  return v[p.ConsumeIntegralInRange<std::size_t>(0, v.size() - 1)];
}

inline std::vector<hsize_t> shape_of(hid_t f, const std::string& path) {
  if (!h5::exists(f, path)) return {};
  h5::handle d = h5::open_dataset(f, path);
  return h5::dataset_shape(d).dims;
}

inline void rewrite(hid_t f, FuzzedDataProvider& p, const std::string& path) {
  std::vector<hsize_t> dims = shape_of(f, path);
  if (dims.empty() || p.ConsumeBool()) {
    dims.assign(p.ConsumeIntegralInRange<std::size_t>(0, 3), 0);
    for (auto& d : dims) d = p.ConsumeIntegralInRange<hsize_t>(0, 12);
  } else if (p.ConsumeBool()) {
    auto& d = dims[p.ConsumeIntegralInRange<std::size_t>(0, dims.size() - 1)];
    d = p.ConsumeIntegralInRange<hsize_t>(0, d + 2);
  }
  hsize_t n = 1;
  for (auto d : dims) n *= d;
  if (n > 20000) return;
  std::vector<double> v(n);
  for (auto& x : v) x = number(p);
  switch (p.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: h5::write_dataset(f, path, H5T_NATIVE_DOUBLE, v.data(), dims); break;
    case 1: {
      std::vector<std::int32_t> w(n);
      for (std::size_t k = 0; k < n; ++k)
        w[k] = std::isfinite(v[k]) && std::abs(v[k]) < 2e9 ? static_cast<std::int32_t>(v[k]) : -1;
      h5::write_dataset(f, path, H5T_NATIVE_INT32, w.data(), dims);
      break;
    }
    default: {
      std::vector<std::string> s(n, p.ConsumeRandomLengthString(8));
      if (dims.size() == 1) h5::write_strings(f, path, s);
    }
  }
}

inline void poke(hid_t f, FuzzedDataProvider& p, const std::string& path) {
  if (!h5::exists(f, path)) return;
  h5::handle d = h5::open_dataset(f, path);
  const h5::shape s = h5::dataset_shape(d);
  const hsize_t n = s.elements();
  if (n == 0 || n > 100000 || (s.cls != H5T_FLOAT && s.cls != H5T_INTEGER)) return;
  std::vector<double> v(n);
  h5::read_rows(d, H5T_NATIVE_DOUBLE, v.data(), 0, static_cast<hsize_t>(-1));
  d.reset();
  v[p.ConsumeIntegralInRange<hsize_t>(0, n - 1)] = number(p);
  if (s.cls == H5T_FLOAT) {
    h5::write_dataset(f, path, H5T_NATIVE_DOUBLE, v.data(), s.dims);
  } else {
    std::vector<std::int64_t> w(n);
    for (std::size_t k = 0; k < n; ++k)
      w[k] = std::isfinite(v[k]) && std::abs(v[k]) < 9e18 ? static_cast<std::int64_t>(v[k]) : -1;
    h5::write_dataset(f, path, H5T_NATIVE_INT64, w.data(), s.dims);
  }
}

inline void attribute(hid_t f, FuzzedDataProvider& p, const std::pair<std::string, std::string>& a) {
  if (!h5::exists(f, a.first)) return;
  h5::handle obj(H5Oopen(f, a.first.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) return;
  switch (p.ConsumeIntegralInRange<int>(0, 6)) {
    case 0: h5::write_attr(obj, a.second, number(p)); break;
    case 1: h5::write_attr(obj, a.second, p.ConsumeIntegral<std::int64_t>()); break;
    case 2: h5::write_attr(obj, a.second, p.ConsumeIntegralInRange<int>(-2, 4)); break;
    case 3: h5::write_attr(obj, a.second, p.ConsumeRandomLengthString(16)); break;
    case 4: {
      std::vector<std::string> s(p.ConsumeIntegralInRange<std::size_t>(0, 4));
      for (auto& x : s) x = p.ConsumeBool() ? "periodic" : p.ConsumeRandomLengthString(8);
      h5::write_attr(obj, a.second, s);
      break;
    }
    case 5: {
      std::vector<double> s(p.ConsumeIntegralInRange<std::size_t>(0, 4));
      for (auto& x : s) x = number(p);
      h5::write_attr(obj, a.second, s);
      break;
    }
    default: H5Adelete(obj, a.second.c_str());
  }
}

// Copies the template into the scratch file and damages it as the input says.
inline void damage(const std::string& template_bytes, FuzzedDataProvider& p, const targets& t) {
  fuzz_write_file(fuzz_scratch_path(), reinterpret_cast<const std::uint8_t*>(template_bytes.data()),
                  template_bytes.size());
  h5::handle f = h5::open_file(fuzz_scratch_path(), true);
  const int ops = p.ConsumeIntegralInRange<int>(1, 6);
  for (int k = 0; k < ops && p.remaining_bytes() > 0; ++k) {
    try {
      switch (p.ConsumeIntegralInRange<int>(0, 4)) {
        case 0: rewrite(f, p, pick(p, t.datasets)); break;
        case 1: case 2: poke(f, p, pick(p, t.datasets)); break;
        case 3: h5::remove_if_exists(f, p.ConsumeBool() ? pick(p, t.datasets) : pick(p, t.groups)); break;
        default: attribute(f, p, pick(p, t.attributes));
      }
    } catch (const edwards::io::io_error&) {
      // A damage step that HDF5 refuses (e.g. under a deleted group) is simply skipped.
    }
  }
  if (!f.close()) __builtin_trap();
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace fuzz_fields
