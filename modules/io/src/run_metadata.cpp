#include "edwards/io/run_metadata.hpp"

#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace edwards::io {

run_metadata& run_metadata::set(const std::string& name, parameter_value value) {
  if (name.empty()) throw std::invalid_argument("run_metadata::set: parameter name is empty; accepted: any non-empty name");
  for (auto& [k, v] : parameters)
    if (k == name) {
      v = std::move(value);
      return *this;
    }
  parameters.emplace_back(name, std::move(value));
  return *this;
}

const parameter_value* run_metadata::find(const std::string& name) const {
  for (const auto& [k, v] : parameters)
    if (k == name) return &v;
  return nullptr;
}

std::string run_metadata::now_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

run_metadata run_metadata::from_command_line(int argc, const char* const* argv, std::string subcommand) {
  run_metadata m;
  if (argc > 0 && argv[0]) m.program = std::filesystem::path(argv[0]).filename().string();
  for (int i = 0; i < argc; ++i) {
    if (i) m.command_line += ' ';
    m.command_line += argv[i] ? argv[i] : "";
  }
  m.subcommand = std::move(subcommand);
  m.creation_time = now_utc();
  return m;
}

bool operator==(const run_metadata& a, const run_metadata& b) {
  return a.program == b.program && a.subcommand == b.subcommand && a.command_line == b.command_line &&
         a.seed == b.seed && a.code_version == b.code_version && a.units.length_m == b.units.length_m &&
         a.units.shear_modulus_pa == b.units.shear_modulus_pa && a.units.density_kg_m3 == b.units.density_kg_m3 &&
         a.length_unit_name == b.length_unit_name && a.creation_time == b.creation_time && a.author == b.author &&
         a.parameters == b.parameters;
}

}  // namespace edwards::io
