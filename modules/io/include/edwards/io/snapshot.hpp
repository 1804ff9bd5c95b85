#pragma once
#include <cstdint>
#include <string>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/io/io_error.hpp"
#include "edwards/io/run_metadata.hpp"
#include "edwards/io/validation.hpp"

namespace edwards::io {

// A packing as read back from any file the io module understands.
struct loaded_packing {
  particle_state state;  // forces and torques zero
  lees_edwards_box box;
  std::uint64_t step = 0;
  double time = 0.0;
  run_metadata meta;
};

// One frame, H5MD layout, written atomically (to <path>.tmp, flushed, fsync'ed, renamed), so a
// kill at any moment leaves either the old file or the new one.
void write_snapshot(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                    std::uint64_t step, double time, const run_metadata& meta);

// Frame `frame` (0-based; -1 = last) of /particles/<group>, where group is "all" or, when the
// file has no "all", its only particle group. Validated (validation.hpp); throws io_error.
loaded_packing read_snapshot(const std::string& path, int frame = -1, const validation_options& opt = {});

// Number of frames stored in a snapshot or trajectory file.
int snapshot_frames(const std::string& path);

// Any packing file: HDF5 (snapshot, trajectory or checkpoint) by its signature, else a LAMMPS data file.
loaded_packing read_packing(const std::string& path, const validation_options& opt = {});

}  // namespace edwards::io
