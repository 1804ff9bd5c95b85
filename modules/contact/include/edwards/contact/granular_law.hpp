#pragma once
#include "edwards/contact/contact_law.hpp"
#include "edwards/contact/damping.hpp"
#include "edwards/contact/hertz.hpp"
#include "edwards/contact/mindlin.hpp"

namespace edwards {

// A contact law composed of a normal, a damping and a tangential part. Each part is a small
// value type; the composition is resolved at compile time and inlined into the pair loop.
template <normal_model Normal, damping_model Damping, tangential_model Tangential>
struct granular_law {
  Normal normal{};
  Damping damping{};
  Tangential tangential{};

  using history = typename Tangential::history;
  static constexpr bool has_history = Tangential::has_history;

  [[nodiscard]] contact_force evaluate(const contact_geometry& g, history& h) const {
    const normal_response nr = normal.evaluate(g.delta, g.r_eff);
    const damping_coefficients gamma = damping.coefficients(g, nr);
    const double fn = nr.force - gamma.normal * g.v_n;
    const vec3 ft = tangential.force(g, nr, fn, gamma.tangential, h);
    return {fn * g.n + ft, ft, nr.energy, nr.force};
  }
};

static_assert(contact_law<granular_law<hertz_normal, no_damping, frictionless>>);
static_assert(contact_law<granular_law<hertz_normal, viscoelastic_damping, mindlin_coulomb>>);

}  // namespace edwards
