#pragma once
// The options every long run shares (shear, fdt, anneal): checkpoints, restart, stopping, health checks.
#include <CLI/CLI.hpp>

#include <string>

#include "edwards/protocols/numerical_health.hpp"
#include "edwards/protocols/run_control.hpp"

namespace edwards::cli {

// Unsigned options: CLI11 would wrap "-3" around to 2^64 - 3; refuse anything but digits.
inline const CLI::Validator whole_number(
    [](std::string& s) {
      const bool ok = !s.empty() && s.size() <= 19 && s.find_first_not_of("0123456789") == std::string::npos;
      return ok ? std::string() : "value " + s + " is not accepted; accepted: a whole number >= 0";
    },
    "INT>=0", "whole number");

inline void add_run_options(CLI::App* sub, std::string& checkpoint, std::string& restart, run_control::options& c,
                            health_limits& h) {
  sub->add_option("--checkpoint", checkpoint, "checkpoint file, replaced atomically (default: <output> with .h5 -> .ckpt.h5)");
  sub->add_option("--checkpoint-every", c.checkpoint_steps, "steps between checkpoints (0: by wall time only)")
      ->capture_default_str()->check(whole_number);
  sub->add_option("--checkpoint-seconds", c.checkpoint_seconds, "wall-clock seconds between checkpoints (0: by steps only)")
      ->capture_default_str();
  sub->add_option("--restart", restart,
                  "continue the run saved in this checkpoint, bit for bit (give the original run's options)")
      ->check(CLI::ExistingFile);
  sub->add_option("--stop-after", c.stop_after_steps,
                  "checkpoint and stop after this many steps, as on SIGINT (0: run to the end)")
      ->capture_default_str()->check(whole_number);
  sub->add_option("--health-every", h.every, "steps between full numerical health checks (0: at checkpoints only)")
      ->capture_default_str()->check(whole_number);
  sub->add_option("--progress-seconds", c.progress_seconds, "seconds between progress lines (0: off)")
      ->capture_default_str();
}

}  // namespace edwards::cli
