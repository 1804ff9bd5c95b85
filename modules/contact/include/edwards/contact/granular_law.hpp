#pragma once
#include <cstddef>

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
  static constexpr bool tangential_forces = has_tangential_forces<Tangential>();
  static constexpr std::size_t lane_state = Tangential::lane_state;
  static void pack(const history& h, double* state) { Tangential::pack(h, state); }
  static void unpack(const double* state, history& h) { Tangential::unpack(state, h); }

  // One contact on plain doubles (the pair loop's blocks, vectorised); state: the packed history.
  [[nodiscard]] lane_force evaluate_lane(const contact_lane& g, double* state) const
    requires lane_damping_model<Damping> && lane_tangential_model<Tangential>
  {
    const normal_response nr = normal.evaluate(g.delta, g.r_eff);
    const damping_coefficients gamma = damping.coefficients(g.m_eff, nr);
    const double fn = nr.force - gamma.normal * g.v_n;
    lane_force out;
    tangential.force_lane(g, nr, fn, gamma.tangential, state, out.tangential);
    for (int k = 0; k < 3; ++k) out.force[k] = fn * g.n[k] + out.tangential[k];
    out.energy = nr.energy;
    out.normal_elastic = nr.force;
    return out;
  }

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
static_assert(lane_contact_law<granular_law<hertz_normal, no_damping, frictionless>>);
static_assert(lane_contact_law<granular_law<hertz_normal, viscoelastic_damping, mindlin_coulomb>>);

}  // namespace edwards
