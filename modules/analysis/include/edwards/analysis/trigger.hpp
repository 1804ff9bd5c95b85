#pragma once
#include <cstdint>
#include <functional>
#include <string>

namespace edwards {

// When to do something (sample, write, checkpoint), as in HOOMD-blue: a pure function of the
// step number, so it carries no state and a resumed run fires at exactly the same steps.
// A default-constructed trigger never fires.
class trigger {
 public:
  trigger() = default;
  trigger(std::function<bool(std::uint64_t)> f, std::string description);

  [[nodiscard]] bool operator()(std::uint64_t step) const { return f_ && f_(step); }
  [[nodiscard]] const std::string& describe() const { return description_; }

 private:
  std::function<bool(std::uint64_t)> f_;
  std::string description_ = "never";
};

// Fires when step >= phase and (step - phase) is a multiple of n (n >= 1).
[[nodiscard]] trigger periodic(std::uint64_t n, std::uint64_t phase = 0);
// Fires at every step > n.
[[nodiscard]] trigger after(std::uint64_t n);
// Fires at every step < n.
[[nodiscard]] trigger before(std::uint64_t n);
// Fires only at step n.
[[nodiscard]] trigger on(std::uint64_t n);
[[nodiscard]] trigger always();
[[nodiscard]] trigger never();

// Combinators: a && b fires when both do, a || b when either does, !a when a does not.
[[nodiscard]] trigger operator&&(trigger a, trigger b);
[[nodiscard]] trigger operator||(trigger a, trigger b);
[[nodiscard]] trigger operator!(trigger a);

}  // namespace edwards
