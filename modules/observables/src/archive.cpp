#include "edwards/observables/archive.hpp"

#include <cmath>
#include <stdexcept>

namespace edwards {

namespace {
constexpr double exact_limit = 9007199254740992.0;  // 2^53

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) out += (k ? "\n" : "") + v[k];
  return out;
}

std::vector<std::string> split(const std::string& s, std::size_t expected) {
  std::vector<std::string> out;
  if (expected == 0) return out;
  std::size_t from = 0;
  for (;;) {
    const auto at = s.find('\n', from);
    out.push_back(s.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) break;
    from = at + 1;
  }
  return out;
}
}  // namespace

const Eigen::MatrixXd& archive::matrix(const std::string& key, Eigen::Index rows, Eigen::Index cols) const {
  const auto it = matrices.find(key);
  if (it == matrices.end()) throw std::invalid_argument("archive: '" + key + "' is missing");
  const auto& m = it->second;
  if ((rows >= 0 && m.rows() != rows) || (cols >= 0 && m.cols() != cols))
    throw std::invalid_argument("archive: '" + key + "' is " + std::to_string(m.rows()) + " x " +
                                std::to_string(m.cols()) + "; expected " + (rows >= 0 ? std::to_string(rows) : "any") +
                                " x " + (cols >= 0 ? std::to_string(cols) : "any"));
  return m;
}

const std::string& archive::string(const std::string& key) const {
  const auto it = strings.find(key);
  if (it == strings.end()) throw std::invalid_argument("archive: '" + key + "' is missing");
  return it->second;
}

void archive::put_series(const std::string& key, const series& s) {
  const auto n = s.samples();
  Eigen::MatrixXd m(n, 2 + s.values.cols());
  for (Eigen::Index r = 0; r < n; ++r) {
    const auto step = static_cast<double>(s.step[static_cast<std::size_t>(r)]);
    if (std::abs(step) > exact_limit) throw std::invalid_argument("archive: series '" + s.name + "' step beyond 2^53");
    m(r, 0) = step;
    m(r, 1) = s.time[static_cast<std::size_t>(r)];
  }
  if (n > 0) m.rightCols(s.values.cols()) = s.values;
  put(key + ".data", std::move(m));
  put(key + ".name", s.name);
  put(key + ".unit", s.unit);
  put(key + ".description", s.description);
  put(key + ".columns", join(s.columns));
  put(key + ".column_count", Eigen::MatrixXd::Constant(1, 1, static_cast<double>(s.columns.size())));
}

series archive::get_series(const std::string& key) const {
  series s;
  s.name = string(key + ".name");
  s.unit = string(key + ".unit");
  s.description = string(key + ".description");
  const auto count = matrix(key + ".column_count", 1, 1)(0, 0);
  s.columns = split(string(key + ".columns"), static_cast<std::size_t>(count));
  if (static_cast<double>(s.columns.size()) != count)
    throw std::invalid_argument("archive: '" + key + ".columns' does not hold " + std::to_string(count) + " names");
  const auto& m = matrix(key + ".data");
  if (m.cols() < 2) throw std::invalid_argument("archive: '" + key + ".data' has fewer than 2 columns");
  const auto n = m.rows();
  for (Eigen::Index r = 0; r < n; ++r) {
    s.step.push_back(static_cast<long long>(m(r, 0)));
    s.time.push_back(m(r, 1));
  }
  // A series that never had a sample keeps the empty matrix of a fresh one.
  if (n > 0) s.values = m.rightCols(m.cols() - 2);
  return s;
}

series archive::get_series(const std::string& key, const std::string& expected_name) const {
  auto s = get_series(key);
  if (s.name != expected_name)
    throw std::invalid_argument("archive: '" + key + "' holds series '" + s.name + "'; expected '" + expected_name + "'");
  return s;
}

void archive::put_integers(const std::string& key, const std::vector<std::int64_t>& v) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), 1);
  for (std::size_t k = 0; k < v.size(); ++k) {
    constexpr std::int64_t limit = std::int64_t{1} << 53;
    const auto d = static_cast<double>(v[k]);
    if (v[k] > limit || v[k] < -limit)
      throw std::invalid_argument("archive: '" + key + "' value " + std::to_string(v[k]) + " beyond 2^53");
    m(static_cast<Eigen::Index>(k), 0) = d;
  }
  put(key, std::move(m));
}

std::vector<std::int64_t> archive::get_integers(const std::string& key) const {
  const auto& m = matrix(key, -1, 1);
  std::vector<std::int64_t> v(static_cast<std::size_t>(m.rows()));
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double d = m(static_cast<Eigen::Index>(k), 0);
    if (!(std::abs(d) <= exact_limit) || d != std::floor(d))
      throw std::invalid_argument("archive: '" + key + "' holds " + std::to_string(d) + "; accepted: whole numbers");
    v[k] = static_cast<std::int64_t>(d);
  }
  return v;
}

}  // namespace edwards
