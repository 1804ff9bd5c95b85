#include "figures.hpp"

#include <cstdlib>
#include <filesystem>

#include <fmt/core.h>

#ifndef EDWARDS_SOURCE_DIR
#define EDWARDS_SOURCE_DIR "."
#endif

namespace edwards::cli {

bool run_script(const std::string& name, const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("EDWARDS_ROOT");
  const fs::path root = env ? fs::path(env) : fs::path(EDWARDS_SOURCE_DIR);
  const fs::path script = root / "scripts" / (name + ".py");
  const fs::path python = root / "scripts" / "python.sh";
  if (!fs::exists(script) || !fs::exists(python)) {
    fmt::print(stderr, "{} not found; set EDWARDS_ROOT to the source tree\n", script.string());
    return false;
  }
  std::string cmd = fmt::format("'{}' '{}'", python.string(), script.string());
  for (const auto& a : args) cmd += fmt::format(" '{}'", a);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) fmt::print(stderr, "`{}` failed (exit {})\n", cmd, rc);
  return rc == 0;
}

bool draw_figures(const std::string& kind, const std::string& h5_path) {
  return run_script("plot_" + kind, {h5_path});
}

}  // namespace edwards::cli
