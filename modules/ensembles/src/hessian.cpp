#include "edwards/ensembles/hessian.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace edwards {

Eigen::MatrixXd energy_hessian(const auxiliary_field& field, Eigen::Index grains) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(3 * grains, 3 * grains);
  for (const auto& c : field.contacts()) {
    if (c.i < 0 || c.j < 0 || c.i >= grains || c.j >= grains)
      throw std::invalid_argument("energy_hessian: a contact names a grain beyond the " + std::to_string(grains) + " given");
    const Eigen::Matrix3d nn = c.n * c.n.transpose();
    const Eigen::Matrix3d k = c.stiffness * nn - c.force_over_distance * (Eigen::Matrix3d::Identity() - nn);
    const Eigen::Index a = 3 * c.i, b = 3 * c.j;
    h.block<3, 3>(a, a) += k;
    h.block<3, 3>(b, b) += k;
    h.block<3, 3>(a, b) -= k;
    h.block<3, 3>(b, a) -= k;
  }
  return h;
}

hessian_spectrum analyse_hessian(const Eigen::MatrixXd& h, double zero_tolerance) {
  hessian_spectrum s;
  if (h.rows() == 0) return s;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(h, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) throw std::runtime_error("analyse_hessian: the eigensolver did not converge");
  const auto& ev = solver.eigenvalues();
  s.lambda_max = ev.cwiseAbs().maxCoeff();
  const double cut = zero_tolerance * s.lambda_max;
  s.lambda_min_nonzero = s.lambda_max;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    const double l = ev[k];
    if (std::abs(l) <= cut) {
      ++s.zero_modes;
      continue;
    }
    ++s.nonzero_modes;
    if (l < 0.0) ++s.negative_modes;
    s.log_pseudo_determinant += std::log(std::abs(l));
    s.lambda_min_nonzero = std::min(s.lambda_min_nonzero, std::abs(l));
  }
  return s;
}

}  // namespace edwards
