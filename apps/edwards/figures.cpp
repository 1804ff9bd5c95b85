#include "figures.hpp"

#include <cstdlib>
#include <filesystem>

#include <fmt/core.h>

#ifndef EDWARDS_SOURCE_DIR
#define EDWARDS_SOURCE_DIR "."
#endif

namespace edwards::cli {

bool draw_figures(const std::string& kind, const std::string& h5_path) {
  namespace fs = std::filesystem;
  const fs::path root = std::getenv("EDWARDS_ROOT") ? fs::path(std::getenv("EDWARDS_ROOT")) : fs::path(EDWARDS_SOURCE_DIR);
  const fs::path script = root / "scripts" / fmt::format("plot_{}.py", kind);
  const fs::path python = root / "scripts" / "python.sh";
  if (!fs::exists(script) || !fs::exists(python)) {
    fmt::print(stderr, "figures: {} not found; set EDWARDS_ROOT to the source tree to draw figures\n", script.string());
    return false;
  }
  const std::string cmd = fmt::format("'{}' '{}' '{}'", python.string(), script.string(), h5_path);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) fmt::print(stderr, "figures: `{}` failed (exit {}); the data in {} is complete\n", cmd, rc, h5_path);
  return rc == 0;
}

}  // namespace edwards::cli
