// The `edwards` command line: one subcommand per experiment (see docs/reference/cli.md).
//
// Exit codes (docs/reliability.md): 0 done; 2 bad input (an option, a config file, an input
// file or a restart that does not match its checkpoint: the message names the field, the value
// and the accepted range); 5 numerical failure (NaN, runaway energy, overlaps: the message says
// what, when and where, and which checkpoint is the last good one); 130 / 143 stopped by SIGINT /
// SIGTERM after checkpointing, 75 stopped by --stop-after (continue with --restart); 1 an internal
// error (a bug: please report it). `pack` returns 3 when its servo did not converge, `reproduce`
// 4 when its report failed.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>

#include "edwards/core/parallel.hpp"
#include "edwards/core/ranks.hpp"
#include "edwards/core/version.hpp"
#include "edwards/io/io_error.hpp"
#include "edwards/protocols/numerical_health.hpp"
#include "ranks_setup.hpp"
#include "registry.hpp"

namespace {

constexpr int exit_internal = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_numerical = 5;

// The option that sets a parameter named in a library message ("shear_rate = -1 is out of
// range ..."): the field's name with '-' for '_' when the subcommand has such an option, or one
// of the few options named otherwise. Returns "" when none is found, and when the message names
// its option itself (e.g. sweep's "--values[0] = ...": the field is not set by its usual option).
std::string option_hint(const CLI::App* sub, const std::string& message) {
  if (!sub || message.find("--") != std::string::npos) return {};
  static const std::pair<const char*, const char*> renamed[] = {
      {"shear_rate", "--rate"}, {"forces", "--force"}, {"target_pressure", "--pressure"},
      {"target_fraction", "--fraction"}};
  std::string hints;
  for (std::size_t at = message.find(" = "); at != std::string::npos; at = message.find(" = ", at + 3)) {
    std::size_t b = at;
    while (b > 0 && (std::isalnum(static_cast<unsigned char>(message[b - 1])) || message[b - 1] == '_')) --b;
    const std::string field = message.substr(b, at - b);
    if (field.empty()) continue;
    std::string option = "--" + field;
    std::replace(option.begin(), option.end(), '_', '-');
    for (const auto& [f, o] : renamed)
      if (field == f) option = o;
    if (option.empty() || !sub->get_option_no_throw(option)) continue;
    if (hints.find(option) == std::string::npos)
      hints += fmt::format("{}{} (config key {} in [{}])", hints.empty() ? "" : ", ", option, option.substr(2),
                           sub->get_name());
  }
  return hints;
}

// An error ends the run. On several MPI ranks it ends every rank: the others may be waiting for
// this one in a collective and would never return.
int failed(int code) {
  if (edwards::ranks().size() > 1) {
    std::fflush(stderr);
    edwards::ranks().abort(code);
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"edwards: statistical mechanics of sheared granular packings.\n"
               "Reproduces Makse & Kurchan (Nature 2002): Einstein and Edwards temperatures.\n"
               "Run `edwards <subcommand> --help` for the options of each step."};
  app.set_version_flag("--version", std::string(edwards::code_version));
  app.require_subcommand(1);
  app.set_config("--config", "", "read options from a TOML/INI config file (keys = long option names)");
  app.allow_config_extras(false);
  // Most people type the program's own options after the subcommand (`edwards shear --config
  // run.toml`). CLI11 2.1 keeps --config on the main app only (the file is read once, after the
  // whole command line, and its [shear] section goes to the subcommand), so an option a
  // subcommand does not know falls through to the main app. Set before the subcommands are
  // attached: they copy the setting when created.
  app.fallthrough();
  unsigned threads = 0;
  app.add_option("--threads", threads,
                 "threads for independent work (replicas, trajectories) and the contact loop of shear and fdt; "
                 "results do not depend on it "
                 "(default: EDWARDS_THREADS, else all cores)")
      ->check(CLI::Range(1u, 1024u));

  edwards::cli::command_line() = {argc, argv};
  auto& all = edwards::cli::registry();
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  std::function<int()> action;
  const CLI::App* chosen = nullptr;
  for (auto& sub : all) {
    auto action_of = sub.attach(app);
    auto* s = app.get_subcommand(sub.name);
    s->footer("Options of `edwards` itself (--config FILE, --threads N) may come before or after the subcommand.");
    s->callback([&action, &chosen, action_of, s] {
      action = action_of;
      chosen = s;
    });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (naming the option) to stderr, or help / version to stdout.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : exit_bad_input;
  }
  const auto who = [] { return edwards::cli::who(); };
  try {
    edwards::cli::start_ranks(chosen ? chosen->get_name() : std::string(), threads);
    if (threads > 0) edwards::set_thread_count(threads);
    return action ? action() : exit_bad_input;
  } catch (const edwards::numerical_failure& e) {
    fmt::print(stderr, "{}: error: {}\n", who(), e.what());
    return failed(exit_numerical);
  } catch (const edwards::io::io_error& e) {
    fmt::print(stderr, "{}: error: {}\n", who(), e.what());
    return failed(exit_bad_input);
  } catch (const std::invalid_argument& e) {
    const auto hint = option_hint(chosen, e.what());
    fmt::print(stderr, "{}: error: {}{}\n", who(), e.what(), hint.empty() ? "" : "; set by " + hint);
    return failed(exit_bad_input);
  } catch (const std::logic_error& e) {
    fmt::print(stderr, "{}: internal error (a bug; please report it with the command line): {}\n", who(), e.what());
    return failed(exit_internal);
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "{}: error: out of memory\n", who());
    return failed(exit_internal);
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: error: {}\n", who(), e.what());
    return failed(exit_internal);
  }
}
