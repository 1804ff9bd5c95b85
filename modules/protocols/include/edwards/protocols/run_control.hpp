#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace edwards {

// What every long loop needs besides physics: progress on stderr (steps/s, strain, ETA), a
// checkpoint cadence by steps or wall time, and a clean stop on SIGINT / SIGTERM.
class run_control {
 public:
  struct options {
    std::string label = "run";
    double progress_seconds = 10.0;        // 0: silent
    std::uint64_t checkpoint_steps = 0;    // 0: not by steps
    double checkpoint_seconds = 600.0;     // 0: not by wall time
  };

  run_control(options o, std::uint64_t first_step, std::uint64_t last_step);

  // Call once per step; true when a checkpoint is due now.
  bool checkpoint_due(std::uint64_t step);
  void report(std::uint64_t step, double strain);
  void checkpoint_written(std::uint64_t step);

  // True once SIGINT or SIGTERM arrived (the loop then checkpoints and returns).
  static bool stop_requested();
  static void request_stop();  // for tests
  static void reset_stop();
  // Installs the handlers (idempotent). The handler only sets a flag.
  static void install_signal_handlers();

  [[nodiscard]] double elapsed_seconds() const;

 private:
  using clock = std::chrono::steady_clock;
  options opt_;
  std::uint64_t first_, last_;
  clock::time_point start_, last_report_, last_checkpoint_;
  std::uint64_t last_checkpoint_step_;
};

}  // namespace edwards
