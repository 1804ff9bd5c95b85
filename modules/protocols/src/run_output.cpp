#include "edwards/protocols/run_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "edwards/io/io_error.hpp"
#include "edwards/io/snapshot.hpp"

namespace edwards {

namespace {

void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw io::io_error(path, "file", std::string("fsync failed: ") + std::strerror(err));
  }
  ::close(fd);
}

void sync_directory_of(const std::string& path) {
  auto dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void publish_rename(const std::string& from, const std::string& to) {
  sync_file(from);
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw io::io_error(to, "file", fmt::format("rename from {} failed: {}", from, std::strerror(errno)));
  sync_directory_of(to);
}

void publish_copy(const std::string& from, const std::string& to) {
  const std::string tmp = to + ".tmp";
  std::error_code ec;
  std::filesystem::copy_file(from, tmp, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw io::io_error(tmp, "file", fmt::format("copy from {} failed: {}", from, ec.message()));
  publish_rename(tmp, to);
}

run_output::run_output(std::string path, const io::run_metadata& meta)
    : path_(std::move(path)), writer_(path_ + ".part", meta) {}

run_output::run_output(std::string path, const io::run_metadata& meta, int frames, const std::string& source)
    : path_(std::move(path)), writer_(path_ + ".part", meta) {
  const int have = frames > 0 ? io::snapshot_frames(source) : 0;
  if (have < frames)
    throw io::io_error(source, "/particles", fmt::format("{} frames; accepted: at least the {} the checkpoint's run had "
                                                         "written (is this the checkpoint's output file?)",
                                                         have, frames));
  // Our own frames, not input: no overlap bound (a frame need not be a sane packing to be kept).
  io::validation_options opt;
  opt.max_overlap_fraction = std::numeric_limits<double>::infinity();
  for (int k = 0; k < frames; ++k) {
    const auto f = io::read_snapshot(source, k, opt);
    append(f.state, f.box, f.step, f.time);
  }
}

void run_output::append(const particle_state& s, const lees_edwards_box& box, std::uint64_t step, double time) {
  writer_.append(s, box, step, time);
  last_step_ = step;
}

void run_output::publish() {
  writer_.flush();
  publish_copy(path_ + ".part", path_);
}

void run_output::finish() {
  writer_.close();
  publish_rename(path_ + ".part", path_);
}

}  // namespace edwards
