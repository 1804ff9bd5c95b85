#include "edwards/observables/response.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "edwards/core/rng.hpp"
#include "edwards/observables/unwrap.hpp"

namespace edwards {

std::vector<double> balanced_signs(const particle_state& s, std::uint64_t seed, std::uint64_t origin_index) {
  const counter_rng rng(seed);
  std::vector<double> eps(s.size(), 0.0);
  for (std::size_t t = 0; t < s.species_table.size(); ++t) {
    std::vector<std::pair<double, Eigen::Index>> keyed;
    for (const auto i : s.members(static_cast<int>(t))) {
      const auto id = static_cast<std::uint64_t>(s.id[static_cast<std::size_t>(i)]);
      keyed.emplace_back(rng.uniform4(origin_index, id, rng_stream::response_signs).u[0], i);
    }
    // Ties (probability ~2^-53) are broken by index, so the result stays deterministic.
    std::sort(keyed.begin(), keyed.end());
    const std::size_t half = keyed.size() / 2;
    for (std::size_t r = 0; r < 2 * half; ++r)
      eps[static_cast<std::size_t>(keyed[r].second)] = r < half ? 1.0 : -1.0;
  }
  return eps;
}

response::response(double amplitude, std::uint64_t seed, std::uint64_t sample_interval, std::size_t max_lags,
                   int axis)
    : amplitude_(amplitude), seed_(seed),
      table_("response", "",
             "integrated response chi (length/force) to a force f eps_i along axis " + std::to_string(axis), axis,
             sample_interval, max_lags) {
  if (!(std::isfinite(amplitude) && amplitude != 0.0))
    throw std::invalid_argument("response: amplitude f = " + std::to_string(amplitude) +
                                " (accepted: finite and non-zero)");
}

Eigen::RowVectorXd response::row(std::size_t k, const particle_state& s, const Eigen::ArrayXd& displacement) const {
  const Eigen::ArrayXd eps = Eigen::Map<const Eigen::ArrayXd>(signs_[k].data(), static_cast<Eigen::Index>(signs_[k].size()));
  return species_mean(s, eps * displacement / amplitude_, &eps);
}

std::size_t response::add_origin(const observation& obs) {
  signs_.push_back(balanced_signs(obs.state, seed_, table_.origin_count()));
  try {
    return table_.add_origin(obs, [&](std::size_t k, const Eigen::ArrayXd& d) { return row(k, obs.state, d); });
  } catch (...) {
    signs_.pop_back();
    throw;
  }
}

void response::sample(const observation& obs) {
  table_.record(obs, [&](std::size_t k, const Eigen::ArrayXd& d) { return row(k, obs.state, d); });
}

void response::reset() {
  table_.reset();
  signs_.clear();
}

void response::save(archive& a, const std::string& key) const {
  table_.save(a, key);
  for (std::size_t k = 0; k < signs_.size(); ++k)
    a.put(key + ".origin" + std::to_string(k) + ".signs",
          Eigen::Map<const Eigen::VectorXd>(signs_[k].data(), static_cast<Eigen::Index>(signs_[k].size())));
}

void response::restore(const archive& a, const std::string& key) {
  lag_table t = table_;
  t.restore(a, key);
  std::vector<std::vector<double>> signs;
  for (std::size_t k = 0; k < t.origin_count(); ++k) {
    const auto& m = a.matrix(key + ".origin" + std::to_string(k) + ".signs", -1, 1);
    signs.emplace_back(m.data(), m.data() + m.size());
  }
  table_ = std::move(t);
  signs_ = std::move(signs);
}

const std::vector<double>& response::signs(std::size_t k) const {
  if (k >= signs_.size())
    throw std::invalid_argument("response::signs: origin k = " + std::to_string(k) + " out of range [0, " +
                            std::to_string(signs_.size()) + ")");
  return signs_[k];
}

}  // namespace edwards
