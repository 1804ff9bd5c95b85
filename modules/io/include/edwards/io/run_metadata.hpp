#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "edwards/core/units.hpp"
#include "edwards/core/version.hpp"

namespace edwards::io {

using parameter_value = std::variant<double, std::int64_t, std::string>;

// Who made a file and with what: recorded as attributes in every file the io module writes
// (root attributes, /h5md, and one /parameters attribute per named parameter, in order).
struct run_metadata {
  std::string program = "edwards";
  std::string subcommand;
  std::string command_line;
  std::uint64_t seed = 0;
  std::string code_version = edwards::code_version;
  unit_system units{};
  std::string length_unit_name = "R_u";
  std::string creation_time;  // ISO 8601 UTC; a writer fills in "now" when empty
  std::string author;         // /h5md/author name; a writer uses $USER (or "unknown") when empty
  std::vector<std::pair<std::string, parameter_value>> parameters;  // ordered, names unique

  // Replaces the value of an existing parameter or appends a new one.
  run_metadata& set(const std::string& name, parameter_value value);
  [[nodiscard]] const parameter_value* find(const std::string& name) const;

  // program = argv[0]'s file name, command_line = argv joined by spaces, creation_time = now.
  static run_metadata from_command_line(int argc, const char* const* argv, std::string subcommand = {});
  static std::string now_utc();  // "2026-01-31T12:00:00Z"

  friend bool operator==(const run_metadata&, const run_metadata&);
};

}  // namespace edwards::io
