#include "edwards/ensembles/blocked_state.hpp"

#include <vector>

namespace edwards {

blocked_state_report report_blocked_state(const auxiliary_field& field) {
  blocked_state_report r;
  const auto& z = field.contact_numbers();
  r.energy = field.energy();
  r.e_block = field.e_block();
  r.mean_contact_force = field.mean_contact_force();
  r.max_force_ratio = field.max_force_ratio();
  r.unbalanced_fraction = field.unbalanced_fraction();
  r.tolerance = field.unbalanced_tolerance();
  r.grains = z.size();
  r.contacts = field.contacts().size();
  if (r.grains == 0) return r;
  r.mean_coordination = 2.0 * static_cast<double>(r.contacts) / static_cast<double>(r.grains);

  // Rattlers: peel off grains with fewer than 4 contacts until none is left.
  std::vector<int> count(z.begin(), z.end());
  std::vector<char> active(r.grains, 1);
  std::size_t live_contacts = r.contacts;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < r.grains; ++a) {
      if (!active[a] || count[a] >= 4) continue;
      active[a] = 0;
      changed = true;
      for (const auto& c : field.contacts()) {
        const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
        if ((i == a && active[j]) || (j == a && active[i])) {
          --count[i == a ? j : i];
          --live_contacts;
        }
      }
    }
  }
  std::size_t live = 0;
  for (char a : active) live += a ? 1 : 0;
  r.rattlers = r.grains - live;
  r.backbone_contacts = live_contacts;
  r.mean_coordination_without_rattlers =
      live ? 2.0 * static_cast<double>(live_contacts) / static_cast<double>(live) : 0.0;
  return r;
}

blocked_state_report report_blocked_state(const particle_state& s, const lees_edwards_box& box,
                                          const hertz_normal& law, double tolerance) {
  auxiliary_field field(law, 0.1, tolerance);
  field.evaluate(s, box);
  return report_blocked_state(field);
}

}  // namespace edwards
