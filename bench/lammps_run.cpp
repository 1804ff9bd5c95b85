#include "lammps_run.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

namespace edwards::bench {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tail(const std::string& text, std::size_t chars = 2000) {
  return text.size() > chars ? text.substr(text.size() - chars) : text;
}

// Single-quoted for /bin/sh.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

lammps_timing parse_loop_time(const std::string& log_text) {
  static const std::regex line(R"(Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps with ([0-9]+) atoms)");
  std::smatch m;
  if (!std::regex_search(log_text, m, line)) throw std::runtime_error("LAMMPS log has no 'Loop time' line");
  lammps_timing t{std::stod(m[1].str()), 1.0, std::stol(m[3].str()), std::stol(m[4].str())};
  static const std::regex cpu(R"(([0-9.]+)% CPU use)");
  std::smatch c;
  const std::string after = m.suffix().str();
  if (std::regex_search(after, c, cpu)) t.cpu_fraction = std::stod(c[1].str()) / 100.0;
  return t;
}

bool lammps_available(const std::string& lmp) {
  const std::string cmd = quote(lmp) + " -h > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

lammps_timing run_lammps(const lammps_run& r) {
  std::filesystem::create_directories(r.work_dir);
  const auto dir = std::filesystem::absolute(r.work_dir);
  const auto log = (dir / "log.lammps").string();
  const auto screen = (dir / "screen.txt").string();
  const std::string cmd = fmt::format(
      "cd {} && OMP_NUM_THREADS=1 {} -nocite -in {} -var data {} -var mu {} -var nsteps {} -log {} -screen {}",
      quote(dir.string()), quote(r.lmp), quote(std::filesystem::absolute(r.deck).string()),
      quote(std::filesystem::absolute(r.data).string()), r.mu, r.steps, quote(log), quote(screen));
  const int rc = std::system(cmd.c_str());
  const std::string text = read_text(log);
  if (rc != 0)
    throw std::runtime_error(fmt::format("lmp failed (status {}) on {}:\n{}", rc, r.deck, tail(text + read_text(screen))));
  try {
    return parse_loop_time(text);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{} ({}):\n{}", e.what(), r.deck, tail(text)));
  }
}

}  // namespace edwards::bench
