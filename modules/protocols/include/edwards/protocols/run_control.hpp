#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace edwards {

// The longest run any protocol accepts, in steps (beyond it a typo in a rate or strain is likelier
// than a real run, and steps as doubles would lose exactness at 2^53).
inline constexpr double max_run_steps = 1e15;

// What every long loop needs besides physics: progress on stderr (steps/s, strain, ETA), a
// checkpoint cadence by steps or wall time, and a clean stop on SIGINT / SIGTERM.
class run_control {
 public:
  struct options {
    std::string label = "run";
    std::string unit = "step";             // what the counts count, in the progress line ("sweep")
    double progress_seconds = 10.0;        // 0: silent
    std::uint64_t checkpoint_steps = 0;    // 0: not by steps
    double checkpoint_seconds = 600.0;     // 0: not by wall time
    std::uint64_t stop_after_steps = 0;    // > 0: stop as on a signal after this many steps (tests, job chunks)
    void validate() const;                 // std::invalid_argument naming the field
  };

  run_control(options o, std::uint64_t first_step, std::uint64_t last_step);

  // Call once per step; true when a checkpoint is due now. (The clock is read every 256 steps.)
  bool checkpoint_due(std::uint64_t step);
  void report(std::uint64_t step, double strain);  // strain NaN: not printed (runs without shear)
  // The same for loops that come back only every many steps (fdt's rounds of parallel
  // trajectories): the clock is read at every call.
  bool checkpoint_due_now(std::uint64_t step);
  void report_now(std::uint64_t step, double strain);
  // Steps from `step` to the next checkpoint by steps or to the stop after stop_after_steps,
  // whichever comes first; `cap` when neither is set or both are farther.
  [[nodiscard]] std::uint64_t steps_to_next_event(std::uint64_t step, std::uint64_t cap) const;
  void checkpoint_written(std::uint64_t step);

  // True when the run has taken stop_after_steps steps since this object was made.
  [[nodiscard]] bool stop_due(std::uint64_t step) const {
    return opt_.stop_after_steps > 0 && step - first_ >= opt_.stop_after_steps;
  }
  // True once SIGINT or SIGTERM arrived (the loop then checkpoints and returns). A second signal
  // of the same kind ends the process at once (the handler is reset to the default).
  static bool stop_requested();
  // The signal that requested the stop (SIGINT, SIGTERM), 0 for request_stop() or none.
  static int stop_signal();
  // The exit code of a stopped run: 128 + signal (130 SIGINT, 143 SIGTERM); 75 (EX_TEMPFAIL)
  // for a stop on request (stop_after_steps): not finished, continue with a restart.
  static int interrupted_exit_code();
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
