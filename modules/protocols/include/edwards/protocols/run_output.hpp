#pragma once
#include <string>

#include "edwards/io/run_metadata.hpp"
#include "edwards/io/trajectory_writer.hpp"

namespace edwards {

// The output file of a long run, complete at every moment. It is written incrementally to
// <path>.part and published as <path> (copied to <path>.tmp, fsync'ed, renamed over <path>) at
// every checkpoint, so a kill at any moment leaves <path> as of the last publication, readable.
// Publish before writing the checkpoint: then the published file holds every frame the
// checkpoint's run had written, and a restart takes them from it. finish() closes the part file
// and renames it over <path>.
class run_output {
 public:
  // A fresh output (any old <path>.part is replaced).
  run_output(std::string path, const io::run_metadata& meta);
  // A restarted run's output: the first `frames` frames of the published file `source` (those
  // written before the checkpoint; normally <path> itself) copied into a new <path>.part.
  // io_error if it has fewer.
  run_output(std::string path, const io::run_metadata& meta, int frames, const std::string& source);

  io::trajectory_writer& writer() { return writer_; }
  // Appends a frame (through writer()), remembering its step.
  void append(const particle_state& s, const lees_edwards_box& box, std::uint64_t step, double time);
  [[nodiscard]] int frames() const { return writer_.frames(); }
  // True when the last frame is at `step` (so a final frame is not written twice).
  [[nodiscard]] bool has_frame_at(std::uint64_t step) const { return frames() > 0 && last_step_ == step; }
  void publish();
  void finish();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  io::trajectory_writer writer_;
  std::uint64_t last_step_ = 0;
};

// Copies `from` to `to` durably: to <to>.tmp, fsync, rename, fsync of the directory.
void publish_copy(const std::string& from, const std::string& to);
// Renames `from` over `to` durably (fsync of the file first, then of the directory).
void publish_rename(const std::string& from, const std::string& to);

}  // namespace edwards
