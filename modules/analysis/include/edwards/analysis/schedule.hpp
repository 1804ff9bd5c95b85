#pragma once
#include <concepts>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace edwards {

// A schedule ("variant" in HOOMD-blue) is a parameter value as a function of a clock t (a step
// count, a stage fraction or a time; the caller decides). Every schedule is a small value type
// with value(t) and describe(); `schedule` erases the type so stages built from a config file
// can hold any of them. Before t = 0 a schedule holds its start value, after its duration its
// end value, so a stage that runs longer than a ramp just keeps the final value.
template <class S>
concept schedule_like = std::copy_constructible<S> && requires(const S& s, double t) {
  { s.value(t) } -> std::convertible_to<double>;
  { s.describe() } -> std::convertible_to<std::string>;
};

class constant_schedule {
 public:
  explicit constant_schedule(double v);
  [[nodiscard]] double value(double) const { return v_; }
  [[nodiscard]] std::string describe() const;

 private:
  double v_;
};

// from + (to - from) t / duration on [0, duration].
class linear_schedule {
 public:
  linear_schedule(double from, double to, double duration);
  [[nodiscard]] double value(double t) const;
  [[nodiscard]] std::string describe() const;

 private:
  double from_, to_, duration_;
};

// Log-linear: from (to / from)^(t / duration) on [0, duration]; from and to must be > 0. For
// quantities spanning decades (T_aux from 3e-8 to 3e-10) so each decade gets equal time.
class geometric_schedule {
 public:
  geometric_schedule(double from, double to, double duration);
  [[nodiscard]] double value(double t) const;
  [[nodiscard]] std::string describe() const;

 private:
  double from_, to_, duration_, log_from_, log_ratio_;
};

// Type-erased schedule. A default-constructed one is empty: value() throws std::logic_error,
// so a parameter that was never given a schedule cannot silently become 0.
class schedule {
 public:
  schedule() = default;
  template <class S>
    requires(!std::same_as<std::remove_cvref_t<S>, schedule>) && schedule_like<S>
  schedule(S s)  // NOLINT(google-explicit-constructor): schedules convert implicitly, like values
      : impl_(std::make_shared<const model<S>>(std::move(s))) {}

  [[nodiscard]] double value(double t) const;
  [[nodiscard]] double operator()(double t) const { return value(t); }
  [[nodiscard]] std::string describe() const;
  [[nodiscard]] bool empty() const { return impl_ == nullptr; }

 private:
  struct concept_base {
    virtual ~concept_base() = default;
    [[nodiscard]] virtual double value(double t) const = 0;
    [[nodiscard]] virtual std::string describe() const = 0;
  };
  template <class S>
  struct model final : concept_base {
    explicit model(S s) : s_(std::move(s)) {}
    [[nodiscard]] double value(double t) const override { return static_cast<double>(s_.value(t)); }
    [[nodiscard]] std::string describe() const override { return s_.describe(); }
    S s_;
  };
  // Immutable and shared: copying a stage (one per branch) copies pointers, not schedules.
  std::shared_ptr<const concept_base> impl_;
};

// A sequence of segments, each a schedule seen on its own local clock t - (start of segment)
// for its duration. After the last segment the schedule holds that segment's end value.
class piecewise_schedule {
 public:
  struct segment {
    schedule shape;
    double duration = 0.0;
  };
  explicit piecewise_schedule(std::vector<segment> segments);
  [[nodiscard]] double value(double t) const;
  [[nodiscard]] std::string describe() const;
  [[nodiscard]] double total_duration() const { return starts_.back() + segments_.back().duration; }

 private:
  std::vector<segment> segments_;
  std::vector<double> starts_;
};

// Parses the text that describe() produces, for schedules given in a config file:
//   "constant(v)", "linear(from, to, duration)", "geometric(from, to, duration)",
//   "piecewise(<schedule> for <duration>, <schedule> for <duration>, ...)"
// e.g. "piecewise(constant(3e-8) for 1000, geometric(3e-8, 3e-10, 1e5) for 1e5)". A bare number
// is a constant. Throws std::invalid_argument naming the position and what was expected.
[[nodiscard]] schedule parse_schedule(std::string_view text);

}  // namespace edwards
