#pragma once
#include <Eigen/Core>

#include "edwards/ensembles/auxiliary_field.hpp"

namespace edwards {

// The Hessian H of the Hertz energy E with respect to the positions (3N x 3N, grain a's
// coordinates at rows 3a..3a+2), from the contacts of the field's last evaluation. Each contact
// (i, j) adds the block K = f' n n^T - (f / d)(I - n n^T) (= -J of pair_jacobian.hpp) to
// H_ii and H_jj and -K to H_ij and H_ji.
//
// Why it is here: as T_aux -> 0 the auxiliary model weights a blocked state b by the Gaussian
// width of exp(-E_block / T_aux) around it, E_block ~ dx^T H^2 dx, i.e. by T_aux^(d/2) / |det' H_b|
// (det' over the d non-zero modes: translations and rattlers removed), while Edwards' hypothesis
// is a flat measure over blocked states. Reweighting by |det' H| turns one into the other.
[[nodiscard]] Eigen::MatrixXd energy_hessian(const auxiliary_field& field, Eigen::Index grains);

struct hessian_spectrum {
  double log_pseudo_determinant = 0.0;  // sum of ln |lambda| over the non-zero modes
  int nonzero_modes = 0;                // |lambda| > zero_tolerance x max |lambda|
  int zero_modes = 0;
  int negative_modes = 0;               // lambda < -zero_tolerance x max |lambda| (not a minimum of E)
  double lambda_max = 0.0, lambda_min_nonzero = 0.0;
};

// Eigenvalues by Eigen's self-adjoint solver (O((3N)^3): 0.1-0.2 s for 200 grains).
[[nodiscard]] hessian_spectrum analyse_hessian(const Eigen::MatrixXd& h, double zero_tolerance = 1e-9);

}  // namespace edwards
