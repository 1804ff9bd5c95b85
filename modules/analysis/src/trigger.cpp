#include "edwards/analysis/trigger.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace edwards {

trigger::trigger(std::function<bool(std::uint64_t)> f, std::string description)
    : f_(std::move(f)), description_(std::move(description)) {
  if (!f_) throw std::invalid_argument("trigger: function is empty");
}

trigger periodic(std::uint64_t n, std::uint64_t phase) {
  if (n == 0) throw std::invalid_argument("periodic trigger: n = 0, accepted: >= 1");
  return {[n, phase](std::uint64_t s) { return s >= phase && (s - phase) % n == 0; },
          fmt::format("periodic({}, {})", n, phase)};
}
trigger after(std::uint64_t n) {
  return {[n](std::uint64_t s) { return s > n; }, fmt::format("after({})", n)};
}
trigger before(std::uint64_t n) {
  return {[n](std::uint64_t s) { return s < n; }, fmt::format("before({})", n)};
}
trigger on(std::uint64_t n) {
  return {[n](std::uint64_t s) { return s == n; }, fmt::format("on({})", n)};
}
trigger always() {
  return {[](std::uint64_t) { return true; }, "always"};
}
trigger never() { return {}; }

trigger operator&&(trigger a, trigger b) {
  std::string d = fmt::format("({} and {})", a.describe(), b.describe());
  return {[a = std::move(a), b = std::move(b)](std::uint64_t s) { return a(s) && b(s); }, std::move(d)};
}
trigger operator||(trigger a, trigger b) {
  std::string d = fmt::format("({} or {})", a.describe(), b.describe());
  return {[a = std::move(a), b = std::move(b)](std::uint64_t s) { return a(s) || b(s); }, std::move(d)};
}
trigger operator!(trigger a) {
  std::string d = fmt::format("not {}", a.describe());
  return {[a = std::move(a)](std::uint64_t s) { return !a(s); }, std::move(d)};
}

}  // namespace edwards
