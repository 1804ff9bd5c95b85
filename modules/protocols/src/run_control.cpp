#include "edwards/protocols/run_control.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>

#include <fmt/core.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "edwards/protocols/parameters.hpp"

namespace edwards {

namespace {
std::atomic<bool> stop_flag{false};
std::atomic<int> stop_sig{0};
extern "C" void on_signal(int signal) {
  stop_sig.store(signal);
  stop_flag.store(true);
  std::signal(signal, SIG_DFL);  // async-signal-safe; a second one ends the process
}
}  // namespace

void run_control::options::validate() const {
  require_range("progress_seconds", progress_seconds, progress_seconds >= 0.0 && std::isfinite(progress_seconds),
                ">= 0, finite (0: silent)");
  require_range("checkpoint_seconds", checkpoint_seconds, checkpoint_seconds >= 0.0 && std::isfinite(checkpoint_seconds),
                ">= 0, finite (0: not by wall time)");
}

run_control::run_control(options o, std::uint64_t first_step, std::uint64_t last_step)
    : opt_(std::move(o)),
      first_(first_step),
      last_(last_step),
      start_(clock::now()),
      last_report_(start_),
      last_checkpoint_(start_),
      last_checkpoint_step_(first_step) {}

bool run_control::checkpoint_due(std::uint64_t step) {
  if (opt_.checkpoint_steps > 0 && step - last_checkpoint_step_ >= opt_.checkpoint_steps) return true;
  if (opt_.checkpoint_seconds > 0.0 && (step & 255U) == 0 &&
      std::chrono::duration<double>(clock::now() - last_checkpoint_).count() >= opt_.checkpoint_seconds)
    return true;
  return false;
}

bool run_control::checkpoint_due_now(std::uint64_t step) {
  if (opt_.checkpoint_steps > 0 && step - last_checkpoint_step_ >= opt_.checkpoint_steps) return true;
  return opt_.checkpoint_seconds > 0.0 &&
         std::chrono::duration<double>(clock::now() - last_checkpoint_).count() >= opt_.checkpoint_seconds;
}

std::uint64_t run_control::steps_to_next_event(std::uint64_t step, std::uint64_t cap) const {
  std::uint64_t n = cap;
  if (opt_.checkpoint_steps > 0) {
    const std::uint64_t next = last_checkpoint_step_ + opt_.checkpoint_steps;
    n = std::min(n, next > step ? next - step : 1);
  }
  if (opt_.stop_after_steps > 0) {
    const std::uint64_t stop = first_ + opt_.stop_after_steps;
    n = std::min(n, stop > step ? stop - step : 1);
  }
  return std::max<std::uint64_t>(n, 1);
}


void run_control::checkpoint_written(std::uint64_t step) {
  last_checkpoint_step_ = step;
  last_checkpoint_ = clock::now();
}

void run_control::report(std::uint64_t step, double strain) {
  if ((step & 1023U) != 0) return;
  report_now(step, strain);
}

void run_control::report_now(std::uint64_t step, double strain) {
  if (opt_.progress_seconds <= 0.0) return;
  const auto now = clock::now();
  if (std::chrono::duration<double>(now - last_report_).count() < opt_.progress_seconds) return;
  last_report_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = static_cast<double>(step - first_);
  const double rate = elapsed > 0.0 ? done / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(last_ - step) / rate : 0.0;
  // Slow counts (sweeps of the replica exchange: seconds each) with three digits, not "0 /s".
  const std::string per_second = rate >= 100.0 ? fmt::format("{:.0f}", rate) : fmt::format("{:.3g}", rate);
  const std::string at = std::isnan(strain) ? std::string() : fmt::format(", strain {:.4f}", strain);
  spdlog::info("{}: {} {} / {} ({:.1f}%){}, {} {}s/s, ETA {:.0f} s", opt_.label, opt_.unit, step, last_,
               100.0 * static_cast<double>(step) / static_cast<double>(last_ ? last_ : 1), at, per_second, opt_.unit, eta);
}

double run_control::elapsed_seconds() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

bool run_control::stop_requested() { return stop_flag.load(); }
int run_control::stop_signal() { return stop_sig.load(); }
int run_control::interrupted_exit_code() {
  const int s = stop_sig.load();
  return s > 0 ? 128 + s : 75;
}
void run_control::request_stop() { stop_flag.store(true); }
void run_control::reset_stop() {
  stop_flag.store(false);
  stop_sig.store(0);
}

void run_control::install_signal_handlers() {
  // Progress and notices go to stderr, so stdout keeps only results.
  static const bool once = [] {
    spdlog::default_logger()->sinks().clear();
    spdlog::default_logger()->sinks().push_back(std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
    return true;
  }();
  (void)once;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

}  // namespace edwards
