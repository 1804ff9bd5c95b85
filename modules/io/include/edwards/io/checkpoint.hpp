#pragma once
#include <cstdint>
#include <map>
#include <string>

#include <Eigen/Core>

#include "edwards/core/state.hpp"
#include "edwards/core/version.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/geometry/neighbor_list.hpp"
#include "edwards/io/io_error.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/validation.hpp"

namespace edwards::io {

// Everything a run needs to continue bit for bit: the state including forces and torques (the
// next half kick uses them, and recomputing them would advance the contact histories twice), the
// box, the clock, the neighbour list as built, the contact histories parallel to the list, the
// random-number counters, and open-ended blobs for observables and schedulers.
struct checkpoint {
  static constexpr int current_format_version = 1;
  int format_version = current_format_version;
  std::string code_version = edwards::code_version;
  particle_state state;
  lees_edwards_box box;
  std::uint64_t step = 0;
  double time = 0.0;
  double dt = 0.0;
  neighbor_list::saved_state neighbors;          // see neighbor_list::save()/restore()
  Eigen::MatrixXd contact_history;               // pair_count x 3, or 0 x 3 when frictionless
  std::uint64_t seed = 0;
  std::map<std::string, std::uint64_t> rng_counters;
  std::map<std::string, Eigen::MatrixXd> blobs;  // observable accumulators, scheduler positions
  std::map<std::string, std::string> strings;
  run_metadata meta;
};

// HDF5, written atomically: <path>.tmp is written, flushed, closed and fsync'ed, then renamed over
// <path>, so a kill at any moment leaves the previous complete checkpoint.
void write_checkpoint(const std::string& path, const checkpoint& c);

// Refuses another format_version by name; validates the state (validation.hpp), the list (row
// starts monotone from 0 to the pair count, neighbours j > i and < N, build positions N x 3 and
// finite), the histories (pair_count x 3 or empty, finite) and the clock. Throws io_error.
checkpoint read_checkpoint(const std::string& path, const validation_options& opt = {});

}  // namespace edwards::io
