#include "edwards/observables/time_origins.hpp"

#include <algorithm>
#include <stdexcept>

#include "edwards/observables/unwrap.hpp"

namespace edwards {

lag_table::lag_table(std::string name, std::string unit, std::string description, int axis,
                     std::uint64_t sample_interval, std::size_t max_lags)
    : name_(std::move(name)), unit_(std::move(unit)), description_(std::move(description)), axis_(axis),
      interval_(sample_interval), max_lags_(max_lags) {
  check_unwrappable_axis(axis, name_.c_str());
  if (sample_interval == 0)
    throw std::invalid_argument(name_ + ": sample_interval = 0 (accepted: >= 1 step)");
}

std::size_t lag_table::add_origin(const observation& obs, const row_function& row) {
  const auto& s = obs.state;
  if (columns_.empty()) {
    for (const auto& sp : s.species_table) columns_.push_back(sp.name);
  } else if (columns_.size() != s.species_table.size()) {
    throw std::invalid_argument(name_ + ": species table changed between origins");
  }
  const std::size_t k = origins_.size();
  origins_.push_back({obs.step, obs.time});
  ids_.push_back(s.id);
  reference_.push_back(unwrapped_coordinate(s, obs.box, axis_));
  series rec;
  rec.name = name_ + "_origin_" + std::to_string(k);
  rec.unit = unit_;
  rec.description = description_ + ", origin at step " + std::to_string(obs.step);
  rec.columns = columns_;
  records_.push_back(std::move(rec));
  record(obs, row);
  return k;
}

void lag_table::record(const observation& obs, const row_function& row) {
  Eigen::ArrayXd now;  // computed once, on the first origin that needs it
  for (std::size_t k = 0; k < origins_.size(); ++k) {
    const auto& o = origins_[k];
    if (obs.step < o.step) continue;  // an origin taken later (e.g. replayed samples)
    const std::uint64_t lag = obs.step - o.step;
    if (lag % interval_ != 0) continue;
    const auto index = static_cast<std::size_t>(lag / interval_);
    auto& rec = records_[k];
    const auto rows = static_cast<std::size_t>(rec.samples());
    if (max_lags_ != 0 && rows >= max_lags_) continue;  // full
    if (index < rows) continue;                         // already recorded
    if (index > rows)
      throw std::logic_error(name_ + ": origin " + std::to_string(k) + " (step " + std::to_string(o.step) +
                             ") missed the lag grid point at step " +
                             std::to_string(o.step + rows * interval_) + "; sample every " +
                             std::to_string(interval_) + " steps");
    if (obs.state.id != ids_[k])
      throw std::logic_error(name_ + ": grains were added, removed or reordered since origin " + std::to_string(k));
    if (now.size() == 0) now = unwrapped_coordinate(obs.state, obs.box, axis_);
    const Eigen::ArrayXd displacement = now - reference_[k];
    rec.append(static_cast<long long>(lag), obs.time - o.time, row(k, displacement));
  }
}

void lag_table::reset() {
  columns_.clear();
  origins_.clear();
  ids_.clear();
  reference_.clear();
  records_.clear();
}

std::size_t lag_table::common_lags() const {
  if (records_.empty()) return 0;
  Eigen::Index n = records_.front().samples();
  for (const auto& r : records_) n = std::min(n, r.samples());
  return static_cast<std::size_t>(n);
}

std::vector<series> lag_table::per_origin_common() const {
  const auto lags = static_cast<Eigen::Index>(common_lags());
  std::vector<series> out;
  for (const auto& r : records_) {
    series c = r;
    c.step.resize(static_cast<std::size_t>(lags));
    c.time.resize(static_cast<std::size_t>(lags));
    c.values.conservativeResize(lags, Eigen::NoChange);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<double> lag_table::lag_times() const {
  if (records_.empty()) return {};
  const auto& t = records_.front().time;
  return {t.begin(), t.begin() + static_cast<std::ptrdiff_t>(common_lags())};
}

Eigen::MatrixXd lag_table::realisations(std::size_t species) const {
  if (!records_.empty() && species >= columns_.size())
    throw std::invalid_argument(name_ + ": species = " + std::to_string(species) + " out of range [0, " +
                                std::to_string(columns_.size()) + ")");
  const auto lags = static_cast<Eigen::Index>(common_lags());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(records_.size()), lags);
  for (std::size_t k = 0; k < records_.size(); ++k)
    m.row(static_cast<Eigen::Index>(k)) = records_[k].values.col(static_cast<Eigen::Index>(species)).head(lags).transpose();
  return m;
}

std::vector<series> lag_table::result() const {
  series mean;
  mean.name = name_;
  mean.unit = unit_;
  mean.description = description_ + ", mean over " + std::to_string(records_.size()) + " time origins";
  mean.columns = columns_;
  const auto lags = static_cast<Eigen::Index>(common_lags());
  if (!records_.empty()) {
    mean.values = Eigen::MatrixXd::Zero(lags, static_cast<Eigen::Index>(columns_.size()));
    for (const auto& r : records_) mean.values += r.values.topRows(lags);
    mean.values /= static_cast<double>(records_.size());
    const auto& front = records_.front();
    mean.step.assign(front.step.begin(), front.step.begin() + lags);
    mean.time.assign(front.time.begin(), front.time.begin() + lags);
  }
  std::vector<series> out{std::move(mean)};
  out.insert(out.end(), records_.begin(), records_.end());
  return out;
}

}  // namespace edwards
