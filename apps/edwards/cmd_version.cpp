// `edwards info`: the code version, the units and the paper's defaults, for bug reports.
#include <fmt/core.h>

#include "edwards/core/species.hpp"
#include "edwards/core/units.hpp"
#include "edwards/core/version.hpp"
#include "registry.hpp"

namespace {
const edwards::cli::registrar info{{"info", 100, [](CLI::App& app) -> std::function<int()> {
  app.add_subcommand("info", "print the code version, the unit system and the grain species");
  return [] {
    const edwards::unit_system u;
    fmt::print("edwards {}\n", edwards::code_version);
    fmt::print("length unit R_u = {} m, time unit t0 = {:.4g} s, pressure unit G = {:.4g} Pa\n",
               u.length_m, u.time_s(), u.pressure_pa());
    for (const auto& s : edwards::paper_species())
      fmt::print("species {:6s} radius {:.6g} mass {:.6g} inertia {:.6g}\n", s.name, s.radius, s.mass, s.inertia);
    return 0;
  };
}}};
}  // namespace
