#include "edwards/analysis/schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace edwards {

namespace {

void check_finite(double v, const char* who, const char* field) {
  if (!std::isfinite(v))
    throw std::invalid_argument(fmt::format("{}: {} = {}, accepted: finite", who, field, v));
}

void check_duration(double d, const char* who) {
  if (!(d > 0.0) || !std::isfinite(d))
    throw std::invalid_argument(fmt::format("{}: duration = {}, accepted: finite and > 0", who, d));
}

// Fraction of the way through [0, duration], clamped.
double fraction(double t, double duration) { return std::clamp(t / duration, 0.0, 1.0); }

}  // namespace

constant_schedule::constant_schedule(double v) : v_(v) { check_finite(v, "constant_schedule", "value"); }
std::string constant_schedule::describe() const { return fmt::format("constant({})", v_); }

linear_schedule::linear_schedule(double from, double to, double duration)
    : from_(from), to_(to), duration_(duration) {
  check_finite(from, "linear_schedule", "from");
  check_finite(to, "linear_schedule", "to");
  check_duration(duration, "linear_schedule");
}
double linear_schedule::value(double t) const {
  const double f = fraction(t, duration_);
  return f >= 1.0 ? to_ : from_ + (to_ - from_) * f;  // the end value exactly, not from + (to - from)
}
std::string linear_schedule::describe() const {
  return fmt::format("linear({}, {}, {})", from_, to_, duration_);
}

geometric_schedule::geometric_schedule(double from, double to, double duration)
    : from_(from), to_(to), duration_(duration) {
  for (auto [v, name] : {std::pair{from, "from"}, std::pair{to, "to"}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(
          fmt::format("geometric_schedule: {} = {}, accepted: finite and > 0 (log interpolation)", name, v));
  check_duration(duration, "geometric_schedule");
  log_from_ = std::log(from);
  log_ratio_ = std::log(to) - log_from_;
}
double geometric_schedule::value(double t) const {
  const double f = fraction(t, duration_);
  if (f <= 0.0) return from_;
  if (f >= 1.0) return to_;
  return std::exp(log_from_ + log_ratio_ * f);
}
std::string geometric_schedule::describe() const {
  return fmt::format("geometric({}, {}, {})", from_, to_, duration_);
}

double schedule::value(double t) const {
  if (!impl_) throw std::logic_error("schedule: value() of an empty schedule (none was assigned)");
  return impl_->value(t);
}
std::string schedule::describe() const { return impl_ ? impl_->describe() : std::string("empty"); }

piecewise_schedule::piecewise_schedule(std::vector<segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw std::invalid_argument("piecewise_schedule: segments is empty, needs >= 1");
  double start = 0.0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    if (segments_[i].shape.empty())
      throw std::invalid_argument(fmt::format("piecewise_schedule: segment {} has an empty schedule", i));
    if (!(segments_[i].duration > 0.0) || !std::isfinite(segments_[i].duration))
      throw std::invalid_argument(fmt::format(
          "piecewise_schedule: segment {} duration = {}, accepted: finite and > 0", i, segments_[i].duration));
    starts_.push_back(start);
    start += segments_[i].duration;
  }
}
double piecewise_schedule::value(double t) const {
  // Segment i owns [start_i, start_i + duration_i); the last one also owns everything after.
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
  const std::size_t i = it == starts_.begin() ? 0 : static_cast<std::size_t>(it - starts_.begin()) - 1;
  const double local = std::min(t - starts_[i], segments_[i].duration);
  return segments_[i].shape.value(local);
}
std::string piecewise_schedule::describe() const {
  std::string s = "piecewise(";
  for (std::size_t i = 0; i < segments_.size(); ++i)
    s += fmt::format("{}{} for {}", i ? ", " : "", segments_[i].shape.describe(), segments_[i].duration);
  return s + ")";
}

namespace {

// Recursive-descent parser for the describe() syntax.
class parser {
 public:
  explicit parser(std::string_view text) : s_(text) {}

  schedule parse_all() {
    schedule out = parse_one();
    skip();
    if (pos_ != s_.size()) fail("end of text");
    return out;
  }

 private:
  [[noreturn]] void fail(std::string_view expected) const {
    throw std::invalid_argument(fmt::format("parse_schedule: at position {} of '{}': expected {}", pos_, s_,
                                            expected));
  }
  void skip() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n')) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!eat(c)) fail(fmt::format("'{}'", c));
  }
  std::string_view word() {
    skip();
    const std::size_t b = pos_;
    while (pos_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    return s_.substr(b, pos_ - b);
  }
  double number() {
    skip();
    double v = 0.0;
    const char* first = s_.data() + pos_;
    const auto [ptr, ec] = std::from_chars(first, s_.data() + s_.size(), v);
    if (ec != std::errc()) fail("a number");
    pos_ += static_cast<std::size_t>(ptr - first);
    return v;
  }
  std::vector<double> numbers(std::size_t n) {
    expect('(');
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) {
      if (i) expect(',');
      v.push_back(number());
    }
    expect(')');
    return v;
  }
  schedule parse_one() {
    skip();
    if (pos_ < s_.size() && !std::isalpha(static_cast<unsigned char>(s_[pos_])))
      return constant_schedule(number());
    const std::string_view name = word();
    if (name == "constant") return constant_schedule(numbers(1)[0]);
    if (name == "linear") {
      const auto v = numbers(3);
      return linear_schedule(v[0], v[1], v[2]);
    }
    if (name == "geometric") {
      const auto v = numbers(3);
      return geometric_schedule(v[0], v[1], v[2]);
    }
    if (name == "piecewise") {
      expect('(');
      std::vector<piecewise_schedule::segment> segs;
      do {
        schedule shape = parse_one();
        if (word() != "for") fail("'for <duration>' after a piecewise segment");
        segs.push_back({std::move(shape), number()});
      } while (eat(','));
      expect(')');
      return piecewise_schedule(std::move(segs));
    }
    pos_ -= name.size();
    fail("a number or one of constant, linear, geometric, piecewise");
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

}  // namespace

schedule parse_schedule(std::string_view text) { return parser(text).parse_all(); }

}  // namespace edwards
