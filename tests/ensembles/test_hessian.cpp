// The Hessian of E against finite differences of the forces, and its spectrum's zero modes.
#include <doctest/doctest.h>

#include <cmath>

#include "edwards/ensembles/hessian.hpp"
#include "random_packing.hpp"

using namespace edwards;

TEST_CASE("energy_hessian equals minus the finite-difference derivative of the contact forces") {
  auto [s, box] = testing::random_packing(20, 0.70, 5);
  auxiliary_field field;
  field.evaluate(s, box);
  const auto h = energy_hessian(field, s.n());
  CHECK((h - h.transpose()).cwiseAbs().maxCoeff() < 1e-14 * h.cwiseAbs().maxCoeff());
  const double eps = 1e-7;
  for (Eigen::Index a : {0, 7, 13}) {
    for (int k = 0; k < 3; ++k) {
      auto plus = s, minus = s;
      plus.x(k, a) += eps;
      minus.x(k, a) -= eps;
      auxiliary_field fp, fm;
      fp.evaluate(plus, box);
      fm.evaluate(minus, box);
      // H_{b, (a,k)} = -dF_b / dx_{a,k}.
      const Eigen::MatrixXd dF = -(fp.grain_forces() - fm.grain_forces()) / (2 * eps);
      for (Eigen::Index b = 0; b < s.n(); ++b)
        for (int l = 0; l < 3; ++l)
          CHECK(h(3 * b + l, 3 * a + k) == doctest::Approx(dF(l, b)).epsilon(1e-5).scale(h.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("analyse_hessian: translations are zero modes; ln det' sums the rest") {
  auto [s, box] = testing::random_packing(20, 0.70, 5);
  auxiliary_field field;
  field.evaluate(s, box);
  const auto sp = analyse_hessian(energy_hessian(field, s.n()));
  CHECK(sp.zero_modes >= 3);  // rigid translations (periodic cell), plus any rattler's 3
  CHECK(sp.nonzero_modes + sp.zero_modes == 3 * s.n());
  Eigen::Matrix3d d = Eigen::Vector3d(1.0, 2.0, 0.0).asDiagonal();
  const auto small = analyse_hessian(d);
  CHECK(small.zero_modes == 1);
  CHECK(small.log_pseudo_determinant == doctest::Approx(std::log(2.0)));
}
