#pragma once
#include <cstdint>
#include <vector>

#include "edwards/contact/hertz.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/neighbor_list.hpp"

namespace edwards {

// One touching pair as seen by the last evaluation (delta > 0), i < j, n from j to i.
struct auxiliary_contact {
  std::int32_t i, j;
  vec3 n;
  double force;                // f = K_n sqrt(R_eff) delta^(3/2), on i along +n
  double stiffness;            // f' = df / ddelta
  double force_over_distance;  // f / d
};

// The auxiliary model of Makse & Kurchan (PHYSICS.md section 6) for frictionless Hertz spheres:
//
//     E       = sum over contacts of (2/5) K_n sqrt(R_eff) delta^(5/2)
//     F_a     = -dE/dx_a, the total elastic contact force on grain a
//     E_block = sum_a |F_a|^2
//     dE_block/dx_a = 2 sum_{b touching a} J_ab (F_a - F_b),  J_ab = d(f n)/dr (pair_jacobian.hpp)
//
// accumulate() adds -(w_E grad E + w_B grad E_block) to state.f, with the weights (w_E, w_B)
// settable at every step: (1, lambda = T*/T_aux) for the potential E + lambda E_block, or the
// rescaled weights the Langevin sampler uses. It needs two passes: the first finds the contacts
// and F_a for every grain, the second applies each pair Jacobian to F_a - F_b. Both are linear in
// the number of contacts and reuse their buffers (no allocation per step once warmed up).
//
// The returned force_totals describe the real packing: energy = E, virial and contacts of the
// elastic contact forces alone (the E_block bias is not a physical stress).
//
// Unbalanced grains: grain a is unbalanced when |F_a| > tolerance * <f>, with <f> the mean contact
// force magnitude over all contacts of the evaluation (0 contacts: no grain is unbalanced). Grains
// without contacts (rattlers) have F_a = 0 and count as balanced. The fraction is over all grains.
class auxiliary_field {
 public:
  explicit auxiliary_field(hertz_normal law = {}, double skin = 0.2, double unbalanced_tolerance = 1e-3);
  static auxiliary_field from_material(double shear_modulus, double poisson_ratio, double skin = 0.2);

  // Weights of E and E_block in the force; both must be finite and >= 0.
  void set_weights(double energy_weight, double block_weight);
  void set_lambda(double lambda) { set_weights(1.0, lambda); }  // potential E + lambda E_block
  [[nodiscard]] double energy_weight() const { return w_e_; }
  [[nodiscard]] double block_weight() const { return w_b_; }

  void set_unbalanced_tolerance(double tolerance);  // > 0
  [[nodiscard]] double unbalanced_tolerance() const { return tolerance_; }

  // The contact pass's Hertz loop on four lanes (AVX2, where the processor has it) or two (SSE2):
  // the same bits either way (auxiliary_field.cpp); false forces two, for the test that says so.
  void set_wide_lanes(bool wide);
  [[nodiscard]] bool wide_lanes() const { return wide_; }

  // force_field concept. dt and step are unused (the field is conservative and memoryless).
  force_totals accumulate(particle_state& s, const lees_edwards_box& box, double dt, std::uint64_t step);
  // The same evaluation without touching s.f (for diagnostics; also refreshes the neighbour list).
  force_totals evaluate(const particle_state& s, const lees_edwards_box& box);
  // E, F_a, E_block and the force-balance diagnostics without the E_block gradient (pass 2, about
  // a third of an evaluation): what a minimiser of E needs. block_forces() is zero after it.
  force_totals evaluate_energy(const particle_state& s, const lees_edwards_box& box);
  // E, F_a and the force-balance diagnostics alone: what one step of a minimiser needs. Nothing
  // else is recorded (a fifth to a quarter of evaluate_energy's cost at 200 grains): contacts() and
  // contact_numbers() are empty, the virial and the curvature bounds zero; totals().contacts counts
  // the contacts. E and F_a are the same bits as evaluate_energy's (the same pass, in the same order).
  force_totals evaluate_descent(const particle_state& s, const lees_edwards_box& box);

  // Results of the last evaluation.
  [[nodiscard]] double energy() const { return totals_.energy; }
  [[nodiscard]] double e_block() const { return e_block_; }
  [[nodiscard]] const force_totals& totals() const { return totals_; }
  [[nodiscard]] const coords& grain_forces() const { return grain_force_; }  // F_a = -grad E
  [[nodiscard]] const coords& block_forces() const { return block_force_; }  // -grad E_block
  [[nodiscard]] const std::vector<auxiliary_contact>& contacts() const { return contacts_; }
  [[nodiscard]] const std::vector<int>& contact_numbers() const { return z_; }
  [[nodiscard]] double mean_contact_force() const { return mean_force_; }
  [[nodiscard]] double max_grain_force() const { return max_grain_force_; }
  [[nodiscard]] double max_force_ratio() const;   // max_a |F_a| / <f>, 0 without contacts
  [[nodiscard]] double unbalanced_fraction() const { return unbalanced_fraction_; }

  // A bound on the largest curvature of the mass-weighted potential w_E E + w_B E_block, i.e. on
  // omega_max^2, for the time-step control: w_E kappa + w_B g. With K the Hessian of E (each pair
  // block has norm s_ab = max(f', f/d)), S_a = sum_b s_ab and M the masses:
  //   kappa >= |M^-1/2 K M^-1/2|, block Gershgorin: max_a S_a / m_a + sum_b s_ab / sqrt(m_a m_b);
  //   g >= |2 M^-1/2 K^2 M^-1/2| = 2 |B|^2, B = M^-1/2 K, by |B|^2 <= |B|_1 |B|_inf: the
  //   Gauss-Newton part of the Hessian of E_block.
  // The remaining term of that Hessian, 2 sum_a F_a . d^2 F_a, is left out: it vanishes at blocked
  // states, and its contact-onset singularity (f'' ~ delta^-1/2, times |F_a - F_b|) is integrable,
  // so Verlet steps through it. Gershgorin overestimates: expect bound / true ~ 2 to 10.
  [[nodiscard]] double curvature_bound(double energy_weight, double block_weight) const;
  [[nodiscard]] double curvature_bound() const { return curvature_bound(w_e_, w_b_); }
  [[nodiscard]] double hessian_bound() const { return kappa_; }  // kappa above
  [[nodiscard]] double gauss_newton_bound() const { return gauss_newton_bound_; }  // g above

  [[nodiscard]] const hertz_normal& law() const { return law_; }
  [[nodiscard]] const neighbor_list& list() const { return list_; }

 private:
  // records: the contacts, virial, contact numbers and curvature bounds (off for evaluate_descent).
  void compute(const particle_state& s, const lees_edwards_box& box, bool block_gradient = true, bool records = true);

  hertz_normal law_;
  neighbor_list list_;
  double tolerance_;
  double w_e_ = 1.0, w_b_ = 0.0;
  bool wide_ = false;

  force_totals totals_;
  double e_block_ = 0.0, mean_force_ = 0.0, max_grain_force_ = 0.0, unbalanced_fraction_ = 0.0;
  double kappa_ = 0.0, gauss_newton_bound_ = 0.0;
  coords grain_force_, block_force_;
  Eigen::ArrayXd stiffness_sum_, column_bound_, inv_sqrt_mass_;
  std::vector<auxiliary_contact> contacts_;
  std::vector<int> z_;
  std::vector<std::uint8_t> moved_;  // grains wrapped since the list was built (neighbor_list::needs_rebuild)
};

static_assert(force_field<auxiliary_field>);

}  // namespace edwards
