// The `edwards` command line: one subcommand per experiment (see docs/reference/cli.md).
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <exception>

#include "edwards/core/version.hpp"
#include "registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"edwards: statistical mechanics of sheared granular packings.\n"
               "Reproduces Makse & Kurchan (Nature 2002): Einstein and Edwards temperatures.\n"
               "Run `edwards <subcommand> --help` for the options of each step."};
  app.set_version_flag("--version", std::string(edwards::code_version));
  app.require_subcommand(1);
  app.set_config("--config", "", "read options from a TOML/INI config file (keys = long option names)");
  app.allow_config_extras(false);

  edwards::cli::command_line() = {argc, argv};
  auto& all = edwards::cli::registry();
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  std::function<int()> action;
  for (auto& sub : all) {
    auto action_of = sub.attach(app);
    app.get_subcommand(sub.name)->callback([&action, action_of] { action = action_of; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return action ? action() : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "edwards: error: {}\n", e.what());
    return 2;
  }
}
