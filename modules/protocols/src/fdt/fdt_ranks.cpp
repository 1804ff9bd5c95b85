// The archive's bytes for fdt_team::gather: a count and, per entry, its key, shape and the
// doubles' bits (matrices) or its text (strings). Only ever read by the same build of the same
// program on another rank of the same run, so no versioning and native byte order.
#include "fdt_ranks.hpp"

#include <cstring>
#include <stdexcept>

namespace edwards::fdt_detail {

namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_text(std::string& out, const std::string& s) {
  put(out, static_cast<std::uint64_t>(s.size()));
  out += s;
}

struct reader {
  const std::string& in;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (n > in.size() - at)
      throw std::runtime_error("fdt: the trajectories gathered from another rank are truncated (" +
                               std::to_string(in.size()) + " bytes)");
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string text() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = in.substr(at, n);
    at += n;
    return s;
  }
};

}  // namespace

std::string archive_bytes(const archive& a) {
  std::string out;
  put(out, static_cast<std::uint64_t>(a.matrices.size()));
  for (const auto& [key, m] : a.matrices) {
    put_text(out, key);
    put(out, static_cast<std::int64_t>(m.rows()));
    put(out, static_cast<std::int64_t>(m.cols()));
    if (m.size() > 0)
      out.append(reinterpret_cast<const char*>(m.data()),
                 static_cast<std::size_t>(m.size()) * sizeof(double));
  }
  put(out, static_cast<std::uint64_t>(a.strings.size()));
  for (const auto& [key, s] : a.strings) {
    put_text(out, key);
    put_text(out, s);
  }
  return out;
}

archive archive_from_bytes(const std::string& bytes) {
  archive a;
  reader r{bytes};
  const auto matrices = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < matrices; ++k) {
    auto key = r.text();
    const auto rows = r.get<std::int64_t>();
    const auto cols = r.get<std::int64_t>();
    if (rows < 0 || cols < 0)
      throw std::runtime_error("fdt: a gathered matrix '" + key + "' has a negative shape");
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    const auto n = static_cast<std::size_t>(m.size()) * sizeof(double);
    r.need(n);
    if (n > 0) std::memcpy(m.data(), bytes.data() + r.at, n);
    r.at += n;
    a.matrices.emplace(std::move(key), std::move(m));
  }
  const auto strings = r.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < strings; ++k) {
    auto key = r.text();
    a.strings.emplace(std::move(key), r.text());
  }
  if (r.at != bytes.size())
    throw std::runtime_error("fdt: the trajectories gathered from another rank have trailing bytes");
  return a;
}

}  // namespace edwards::fdt_detail
