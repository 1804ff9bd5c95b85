#include "registry.hpp"

namespace edwards::cli {
std::vector<subcommand>& registry() {
  static std::vector<subcommand> all;
  return all;
}
}  // namespace edwards::cli
