#pragma once
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace edwards::cli {

// A subcommand adds its options to the app and returns the action to run when it is chosen.
struct subcommand {
  std::string name;
  int order;  // position in --help
  std::function<std::function<int()>(CLI::App&)> attach;
};

std::vector<subcommand>& registry();

// The process's argc/argv, recorded in every output file.
struct invocation {
  int argc = 0;
  const char* const* argv = nullptr;
};
invocation& command_line();

struct registrar {
  explicit registrar(subcommand s) { registry().push_back(std::move(s)); }
};

}  // namespace edwards::cli
