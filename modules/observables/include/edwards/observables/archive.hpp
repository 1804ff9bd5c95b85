#pragma once
#include <concepts>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/core/series.hpp"

namespace edwards {

// Named matrices and strings that observables save their accumulators to, for checkpoints.
// Restoring an archive into a freshly constructed observable with the same constructor
// arguments continues it bit for bit. Keys are dotted paths ("bg.0.energy.data"); the maps have
// the shape of io::checkpoint's blobs and strings, so a checkpoint carries an archive as it is.
struct archive {
  std::map<std::string, Eigen::MatrixXd> matrices;
  std::map<std::string, std::string> strings;

  void put(const std::string& key, Eigen::MatrixXd m) { matrices[key] = std::move(m); }
  void put(const std::string& key, std::string s) { strings[key] = std::move(s); }
  // Missing keys and wrong shapes throw std::invalid_argument naming the key (a damaged or
  // foreign checkpoint). rows / cols < 0: any.
  [[nodiscard]] const Eigen::MatrixXd& matrix(const std::string& key, Eigen::Index rows = -1,
                                              Eigen::Index cols = -1) const;
  [[nodiscard]] const std::string& string(const std::string& key) const;
  [[nodiscard]] bool contains(const std::string& key) const {
    return matrices.contains(key) || strings.contains(key);
  }

  // A series, exactly: [step, time, values...] as one matrix (steps are exact below 2^53) and
  // its name, unit, description and columns as strings.
  void put_series(const std::string& key, const series& s);
  [[nodiscard]] series get_series(const std::string& key) const;
  // The same, refusing a series of another name (an archive of another observable).
  [[nodiscard]] series get_series(const std::string& key, const std::string& expected_name) const;

  // Whole numbers (counters, ids) stored as doubles; refused beyond 2^53, where doubles skip.
  void put_integers(const std::string& key, const std::vector<std::int64_t>& v);
  [[nodiscard]] std::vector<std::int64_t> get_integers(const std::string& key) const;
};

// An observable whose accumulators can be saved and restored (checkpoint and restart).
template <class O>
concept saveable = requires(const O& co, O& o, archive& a, const archive& ca, const std::string& key) {
  co.save(a, key);
  o.restore(ca, key);
};

}  // namespace edwards
