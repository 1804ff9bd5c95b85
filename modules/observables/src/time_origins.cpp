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

void lag_table::save(archive& a, const std::string& key) const {
  const auto k = static_cast<Eigen::Index>(origins_.size());
  std::vector<std::int64_t> header{axis_, static_cast<std::int64_t>(interval_), static_cast<std::int64_t>(max_lags_),
                                   static_cast<std::int64_t>(origins_.size())};
  a.put_integers(key + ".header", header);
  a.put(key + ".name", name_);
  std::string columns;
  for (std::size_t c = 0; c < columns_.size(); ++c) columns += (c ? "\n" : "") + columns_[c];
  a.put(key + ".columns", columns);
  a.put_integers(key + ".column_count", {static_cast<std::int64_t>(columns_.size())});
  std::vector<std::int64_t> steps;
  Eigen::MatrixXd times(k, 1);
  for (Eigen::Index o = 0; o < k; ++o) {
    steps.push_back(static_cast<std::int64_t>(origins_[static_cast<std::size_t>(o)].step));
    times(o, 0) = origins_[static_cast<std::size_t>(o)].time;
  }
  a.put_integers(key + ".origin_steps", steps);
  a.put(key + ".origin_times", std::move(times));
  for (std::size_t o = 0; o < origins_.size(); ++o) {
    const auto at = key + ".origin" + std::to_string(o);
    a.put_integers(at + ".ids", ids_[o]);
    a.put(at + ".reference", Eigen::MatrixXd(reference_[o].matrix()));
    a.put_series(at + ".rows", records_[o]);
  }
}

void lag_table::restore(const archive& a, const std::string& key) {
  const auto header = a.get_integers(key + ".header");
  if (header.size() != 4 || header[0] != axis_ || header[1] != static_cast<std::int64_t>(interval_) ||
      header[2] != static_cast<std::int64_t>(max_lags_) || header[3] < 0 || a.string(key + ".name") != name_)
    throw std::invalid_argument("archive: '" + key + "' is not a " + name_ + " table with axis " + std::to_string(axis_) +
                                ", interval " + std::to_string(interval_) + ", max_lags " + std::to_string(max_lags_));
  const auto k = static_cast<std::size_t>(header[3]);
  const auto count = a.get_integers(key + ".column_count");
  std::vector<std::string> columns;
  if (count.size() == 1 && count[0] > 0) {
    const auto& joined = a.string(key + ".columns");
    std::size_t from = 0;
    for (;;) {
      const auto at = joined.find('\n', from);
      columns.push_back(joined.substr(from, at == std::string::npos ? std::string::npos : at - from));
      if (at == std::string::npos) break;
      from = at + 1;
    }
  }
  if (count.size() != 1 || static_cast<std::int64_t>(columns.size()) != count[0])
    throw std::invalid_argument("archive: '" + key + ".columns' does not match its column count");
  const auto steps = a.get_integers(key + ".origin_steps");
  const auto& times = a.matrix(key + ".origin_times", static_cast<Eigen::Index>(k), 1);
  if (steps.size() != k) throw std::invalid_argument("archive: '" + key + ".origin_steps' has the wrong length");
  lag_table t = *this;
  t.reset();
  t.columns_ = std::move(columns);
  for (std::size_t o = 0; o < k; ++o) {
    const auto at = key + ".origin" + std::to_string(o);
    if (steps[o] < 0) throw std::invalid_argument("archive: '" + key + ".origin_steps' holds a negative step");
    t.origins_.push_back({static_cast<std::uint64_t>(steps[o]), times(static_cast<Eigen::Index>(o), 0)});
    t.ids_.push_back(a.get_integers(at + ".ids"));
    const auto& ref = a.matrix(at + ".reference", static_cast<Eigen::Index>(t.ids_.back().size()), 1);
    t.reference_.push_back(ref.col(0).array());
    t.records_.push_back(a.get_series(at + ".rows"));
  }
  *this = std::move(t);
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
