#include "registry.hpp"

namespace edwards::cli {
std::vector<subcommand>& registry() {
  static std::vector<subcommand> all;
  return all;
}
invocation& command_line() {
  static invocation inv;
  return inv;
}
}  // namespace edwards::cli
