#pragma once
// Shared by the reliability tests: a scratch directory, a small prepared packing, the `edwards`
// program as a child process, and a comparison of every dataset of two HDF5 files.
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/packing.hpp"
#include "test_support.hpp"

extern char** environ;

namespace edwards::test {

using testing::same_bits;
using testing::scratch_dir;


// A jammed packing of 64 grains (a few seconds to prepare), made once per test binary.
inline const packing& small_packing() {
  static const packing p = [] {
    packing_parameters pp;
    pp.grains = 64;
    pp.seed = 11;
    return prepare_packing(pp);
  }();
  return p;
}

inline io::loaded_packing small_start() {
  const auto& p = small_packing();
  io::loaded_packing s;
  s.state = p.state;
  s.box = p.box;
  return s;
}

inline void write_small_packing(const std::string& path) {
  const auto& p = small_packing();
  io::run_metadata meta;
  meta.subcommand = "pack";
  io::write_snapshot(path, p.state, p.box, 0, 0.0, meta);
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `edwards args...` as a child process, stdout and stderr to files.
struct child_process {
  pid_t pid = -1;
  std::string out, err;

  child_process(const std::vector<std::string>& args, const std::string& log_prefix)
      : out(log_prefix + ".out"), err(log_prefix + ".err") {
    std::vector<std::string> argv_s{EDWARDS_BIN};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid, EDWARDS_BIN, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error(std::string("posix_spawn: ") + std::strerror(rc));
  }
  // Exit code, or 128 + signal.
  int wait() {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) throw std::runtime_error("waitpid failed");
    pid = -1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return -1;
  }
  // True if it has exited (then `code` is set).
  bool poll(int& code) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == 0) return false;
    pid = -1;
    code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  void signal(int sig) const { ::kill(pid, sig); }
  [[nodiscard]] std::string stderr_text() const { return read_text(err); }
  [[nodiscard]] std::string stdout_text() const { return read_text(out); }
};

struct run_result {
  int code;
  std::string out, err;
};

inline run_result run_edwards(const std::vector<std::string>& args, const std::string& log_prefix) {
  child_process c(args, log_prefix);
  const int code = c.wait();
  return {code, c.stdout_text(), c.stderr_text()};
}

// Every dataset of an HDF5 file: path -> contents (raw bytes in the native type; strings as
// text). Attributes (creation time, command line) are left out on purpose.
inline std::map<std::string, std::string> datasets(const std::string& path) {
  std::map<std::string, std::string> out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + path);
  struct ctx {
    std::map<std::string, std::string>* out;
  } c{&out};
  H5Lvisit(
      f, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t loc, const char* name, const H5L_info_t*, void* data) -> herr_t {
        const hid_t obj = H5Oopen(loc, name, H5P_DEFAULT);
        if (obj < 0) return 0;
        const bool is_dataset = H5Iget_type(obj) == H5I_DATASET;
        H5Oclose(obj);
        if (!is_dataset) return 0;
        auto& o = *static_cast<ctx*>(data)->out;
        const hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
        const hid_t ft = H5Dget_type(d);
        const hid_t sp = H5Dget_space(d);
        const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
        std::string bytes;
        if (H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0) {
          const hid_t mt = H5Tcopy(H5T_C_S1);
          H5Tset_size(mt, H5T_VARIABLE);
          std::vector<char*> ptrs(n, nullptr);
          if (n > 0) H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
          for (auto* p : ptrs) bytes += std::string(p ? p : "") + '\0';
          if (n > 0) H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, ptrs.data());
          H5Tclose(mt);
        } else {
          const hid_t mt = H5Tget_native_type(ft, H5T_DIR_ASCEND);
          bytes.resize(n * H5Tget_size(mt));
          if (n > 0) H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
          H5Tclose(mt);
        }
        H5Sclose(sp);
        H5Tclose(ft);
        H5Dclose(d);
        o[name] = std::move(bytes);
        return 0;
      },
      &c);
  H5Fclose(f);
  return out;
}

// The names of the datasets that differ (or exist in one file only); empty when identical.
inline std::vector<std::string> differing_datasets(const std::string& a, const std::string& b) {
  const auto da = datasets(a), db = datasets(b);
  std::vector<std::string> diff;
  for (const auto& [k, v] : da)
    if (!db.contains(k) || db.at(k) != v) diff.push_back(k);
  for (const auto& [k, v] : db)
    if (!da.contains(k)) diff.push_back(k + " (only in " + b + ")");
  return diff;
}

}  // namespace edwards::test
