#pragma once
#include <cstddef>

#include "edwards/contact/hertz.hpp"
#include "edwards/core/state.hpp"
#include "edwards/ensembles/auxiliary_field.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// How close a configuration is to a blocked state (every grain in force balance), for the
// annealing experiment: the numbers to print or record at the end of each path.
//
// Criterion: grain a is unbalanced when |F_a| > tolerance * <f>, <f> the mean contact force
// magnitude; the configuration is blocked to within `tolerance` when max_force_ratio <= tolerance
// (equivalently unbalanced_fraction == 0). Rattlers: grains left with fewer than 4 contacts
// (d + 1, the minimum for a stable frictionless grain in 3-D) after repeatedly removing such
// grains; a rattler without contacts has F_a = 0 and counts as balanced.
//
// Jammed: blocked says every grain is in force balance, which a configuration with few weak
// contacts can also be (in the limit, one with no contacts at all). Jammed asks for a rigid
// contact network as well: the backbone (what is left after the rattlers are peeled off) has at
// least d (N_bb - 1) + 1 contacts, the minimum for a rigid frictionless packing in a periodic
// cell (Goodrich, Liu & Nagel, PRL 109, 095704, 2012: d N_bb constraints less the d global
// translations, plus one for a positive pressure).
struct blocked_state_report {
  double energy = 0.0;                 // E, sum of the Hertz contact energies
  double e_block = 0.0;                // sum_a |F_a|^2
  double mean_contact_force = 0.0;     // <f>
  double max_force_ratio = 0.0;        // max_a |F_a| / <f> (0 without contacts)
  double unbalanced_fraction = 0.0;    // over all grains
  double tolerance = 0.0;              // the one used for unbalanced_fraction
  double mean_coordination = 0.0;      // 2 contacts / N
  double mean_coordination_without_rattlers = 0.0;  // 2 contacts among non-rattlers / their number
  std::size_t grains = 0, contacts = 0, rattlers = 0;
  std::size_t backbone_contacts = 0;   // contacts between non-rattlers

  [[nodiscard]] bool blocked() const { return contacts > 0 && max_force_ratio <= tolerance; }
  [[nodiscard]] bool jammed() const {
    const std::size_t backbone = grains - rattlers;
    return backbone >= 2 && backbone_contacts >= 3 * (backbone - 1) + 1;
  }
};

// From the last evaluation of a field (e.g. auxiliary_langevin::field()); no recomputation.
[[nodiscard]] blocked_state_report report_blocked_state(const auxiliary_field& field);

// Evaluates a state from scratch with its own neighbour list. tolerance > 0.
[[nodiscard]] blocked_state_report report_blocked_state(const particle_state& s, const lees_edwards_box& box,
                                                        const hertz_normal& law = {}, double tolerance = 1e-3);

}  // namespace edwards
