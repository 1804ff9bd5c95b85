#pragma once
#include <concepts>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "edwards/analysis/schedule.hpp"
#include "edwards/analysis/trigger.hpp"

namespace edwards {

// What the scheduler needs from a dynamics. Defined here, not taken from edwards/dynamics, so
// the analysis module depends on core only; every edwards::dynamics that is also parametrized
// satisfies it. Copyable because a branch starts from a copy of the saved dynamics.
template <class D>
concept schedulable = std::copy_constructible<D> && requires(D& d, const D& cd, std::string_view name, double v) {
  d.step();
  d.set_parameter(name, v);
  { cd.time() } -> std::convertible_to<double>;
  { cd.step_count() } -> std::convertible_to<std::uint64_t>;
};

// The clock a stage's schedules are evaluated on, before each step.
enum class schedule_clock {
  local_step,      // steps already taken in this stage: 0, 1, ..., duration - 1 (default)
  local_fraction,  // local_step / duration, in [0, 1)
  global_step,     // d.step_count()
  time,            // d.time()
};

// One stage of an annealing protocol. Before each step every parameter's schedule is evaluated
// on the stage clock and passed to d.set_parameter(name, value) (in name order). After each step,
// with k = steps taken in this stage (1..duration), on_record(d, stage, k) is called if record(k).
// The initial state of a stage is not recorded: it is the final state of the previous one.
template <class D>
struct stage {
  std::string name;
  std::uint64_t duration = 0;  // steps
  std::map<std::string, schedule, std::less<>> parameters;
  schedule_clock clock = schedule_clock::local_step;
  trigger record;  // never fires unless set
  std::function<void(const D&, const stage&, std::uint64_t local_step)> on_record;
};

// Where the scheduler is: path index (0 outside run_paths), stage index and steps taken in that
// stage. Plain integers so a checkpoint can store them; resume() continues from here.
// A finished run has stage == number of stages and local_step == 0.
struct scheduler_position {
  std::uint64_t path = 0;
  std::uint64_t stage = 0;
  std::uint64_t local_step = 0;
  bool operator==(const scheduler_position&) const = default;
};

// Runs sequences of stages on a dynamics and branches into several paths from one state.
// Stopping: set_stop(predicate) is asked after every step (after on_record) and request_stop()
// may be called from a callback or a signal handler's flag check; run() then returns early with
// the position reached. Saving the dynamics and that position and calling resume() later gives
// exactly the same sequence of set_parameter calls and records as an uninterrupted run, because
// schedules and triggers are pure functions of the stage clock.
template <schedulable D>
class annealing_scheduler {
 public:
  using stage_type = stage<D>;
  using path_type = std::vector<stage<D>>;

  void set_stop(std::function<bool(const scheduler_position&)> stop) { stop_ = std::move(stop); }
  void request_stop() { stop_requested_ = true; }

  // Runs the stages from the start; returns true when all of them finished.
  bool run(D& d, const std::vector<stage<D>>& stages) { return resume(d, stages, scheduler_position{}); }

  // Continues from `from` (path index is kept as given); returns true when all stages finished.
  bool resume(D& d, const std::vector<stage<D>>& stages, const scheduler_position& from) {
    check(stages, from);
    position_ = from;
    for (std::size_t s = static_cast<std::size_t>(from.stage); s < stages.size(); ++s) {
      const stage<D>& st = stages[s];
      const std::uint64_t k0 = s == from.stage ? from.local_step : 0;
      for (std::uint64_t k = k0; k < st.duration; ++k) {
        position_.stage = s;
        position_.local_step = k;
        apply(d, st, k);
        d.step();
        position_.local_step = k + 1;
        if (st.on_record && st.record(k + 1)) st.on_record(d, st, k + 1);
        if (stop_requested_ || (stop_ && stop_(position_))) {
          stop_requested_ = false;  // consumed: the next resume() runs
          normalize(stages);
          return position_.stage == stages.size();
        }
      }
    }
    position_.stage = stages.size();
    position_.local_step = 0;
    return true;
  }

  // Runs every path from its own copy of `from` and returns the final dynamics of each path, in
  // order. If stopped, returns the finished paths plus the partly run one (last), with position()
  // telling where; pass them to resume_paths() to continue.
  std::vector<D> run_paths(const D& from, const std::vector<path_type>& paths) {
    return resume_paths(from, paths, {}, scheduler_position{});
  }

  // Continues run_paths(): `done` holds the dynamics of paths 0..at.path, the last one being the
  // partly run path at position `at` (empty `done` with `at` = {} starts from scratch).
  std::vector<D> resume_paths(const D& from, const std::vector<path_type>& paths, std::vector<D> done,
                              const scheduler_position& at) {
    if (!(done.empty() && at == scheduler_position{}) && done.size() != at.path + 1)
      throw std::invalid_argument("annealing_scheduler::resume_paths: done has " + std::to_string(done.size()) +
                                  " dynamics but position.path = " + std::to_string(at.path) +
                                  ", accepted: path + 1");
    if (at.path >= paths.size() && !paths.empty())
      throw std::invalid_argument("annealing_scheduler::resume_paths: position.path = " + std::to_string(at.path) +
                                  ", accepted: < " + std::to_string(paths.size()));
    scheduler_position pos = at;
    for (std::size_t p = static_cast<std::size_t>(at.path); p < paths.size(); ++p) {
      if (done.size() == p) done.push_back(from);  // a new branch: a fresh copy of the saved state
      if (p != at.path) pos = scheduler_position{p, 0, 0};
      if (!resume(done.back(), paths[p], pos)) return done;
    }
    return done;
  }

  // The position during a callback (stage, steps taken) or after run/resume returned.
  [[nodiscard]] const scheduler_position& position() const { return position_; }

  // Evaluates a stage's parameters for local step k and hands them to the dynamics.
  static void apply(D& d, const stage<D>& st, std::uint64_t k) {
    if (st.parameters.empty()) return;
    double t = 0.0;
    switch (st.clock) {
      case schedule_clock::local_step: t = static_cast<double>(k); break;
      case schedule_clock::local_fraction:
        t = static_cast<double>(k) / static_cast<double>(st.duration);
        break;
      case schedule_clock::global_step: t = static_cast<double>(d.step_count()); break;
      case schedule_clock::time: t = static_cast<double>(d.time()); break;
    }
    for (const auto& [name, sched] : st.parameters) d.set_parameter(name, sched.value(t));
  }

 private:
  static void check(const std::vector<stage<D>>& stages, const scheduler_position& from) {
    if (from.stage > stages.size())
      throw std::invalid_argument("annealing_scheduler: position.stage = " + std::to_string(from.stage) +
                                  ", accepted: <= " + std::to_string(stages.size()));
    if (from.stage < stages.size() && from.local_step > stages[from.stage].duration)
      throw std::invalid_argument("annealing_scheduler: position.local_step = " + std::to_string(from.local_step) +
                                  " in stage '" + stages[from.stage].name + "', accepted: <= duration " +
                                  std::to_string(stages[from.stage].duration));
    if (from.stage == stages.size() && from.local_step != 0)
      throw std::invalid_argument("annealing_scheduler: position.local_step = " + std::to_string(from.local_step) +
                                  " after the last stage, accepted: 0");
    for (const auto& st : stages)
      for (const auto& [name, sched] : st.parameters)
        if (sched.empty())
          throw std::invalid_argument("annealing_scheduler: stage '" + st.name + "' parameter '" + name +
                                      "' has an empty schedule");
  }
  // A stage whose steps are all taken is reported as the start of the next one.
  void normalize(const std::vector<stage<D>>& stages) {
    while (position_.stage < stages.size() && position_.local_step >= stages[position_.stage].duration) {
      ++position_.stage;
      position_.local_step = 0;
    }
  }

  std::function<bool(const scheduler_position&)> stop_;
  bool stop_requested_ = false;
  scheduler_position position_;
};

}  // namespace edwards
