// The auxiliary field against finite differences of its own energies (E and E_block), against the
// plain Hertz contact loop, and against Newton's third law, in periodic and Lees-Edwards boxes.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include <Eigen/Eigenvalues>

#include "edwards/ensembles/auxiliary_field.hpp"
#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "random_packing.hpp"

using namespace edwards;

namespace {

struct energies {
  double e, e_block;
};

energies energies_at(auxiliary_field& field, const particle_state& s, const lees_edwards_box& box) {
  field.evaluate(s, box);
  return {field.energy(), field.e_block()};
}

// Central differences of E and E_block in every coordinate; returns the largest deviation from
// the analytic gradients, relative to the largest gradient component.
// Step: the truncation error h^2 E''' stays below 1e-10 of the gradient scale except for contacts
// with delta ~ h, and the round-off eps E / h is ~1e-10 relative at h = 1e-6.
energies gradient_errors(auxiliary_field& field, particle_state s, const lees_edwards_box& box) {
  field.evaluate(s, box);
  const coords grad_e = -field.grain_forces();
  const coords grad_b = -field.block_forces();
  const double h = 1e-6;
  double err_e = 0.0, err_b = 0.0;
  for (Eigen::Index a = 0; a < s.n(); ++a)
    for (int k = 0; k < 3; ++k) {
      const double x0 = s.x(k, a);
      s.x(k, a) = x0 + h;
      const auto plus = energies_at(field, s, box);
      s.x(k, a) = x0 - h;
      const auto minus = energies_at(field, s, box);
      s.x(k, a) = x0;
      err_e = std::max(err_e, std::abs((plus.e - minus.e) / (2 * h) - grad_e(k, a)));
      err_b = std::max(err_b, std::abs((plus.e_block - minus.e_block) / (2 * h) - grad_b(k, a)));
    }
  return {err_e / grad_e.cwiseAbs().maxCoeff(), err_b / grad_b.cwiseAbs().maxCoeff()};
}

// Contacts whose minimum image crosses a z face (|z_i - z_j| > L/2).
int contacts_across_z(const auxiliary_field& field, const particle_state& s, const lees_edwards_box& box) {
  int count = 0;
  for (const auto& c : field.contacts())
    if (std::abs(s.x(2, c.i) - s.x(2, c.j)) > 0.5 * box.length()) ++count;
  return count;
}

}  // namespace

TEST_CASE("grad E and grad E_block match finite differences in a dense periodic packing") {
  auto p = testing::random_packing(48, 0.65, 7);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  field.evaluate(p.state, p.box);
  REQUIRE(field.contacts().size() > 100);  // dense: many overlaps, ~4 per grain at least
  const auto err = gradient_errors(field, p.state, p.box);
  CHECK(err.e < 1e-6);
  CHECK(err.e_block < 1e-6);
}

TEST_CASE("... and across a Lees-Edwards boundary with a nonzero offset") {
  for (double strain : {0.137, 0.61}) {
    auto p = testing::random_packing(40, 0.65, 11, strain);
    REQUIRE(p.box.offset() > 0.1);
    auto field = auxiliary_field::from_material(1.0, 0.2);
    field.evaluate(p.state, p.box);
    REQUIRE(contacts_across_z(field, p.state, p.box) > 3);
    const auto err = gradient_errors(field, p.state, p.box);
    CHECK(err.e < 1e-6);
    CHECK(err.e_block < 1e-6);
  }
}

TEST_CASE("F_a and E agree with the frictionless Hertz contact loop") {
  auto p = testing::random_packing(40, 0.65, 3, 0.3);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  field.evaluate(p.state, p.box);
  using law_t = granular_law<hertz_normal, no_damping, frictionless>;
  pair_force_field<law_t> hertz(law_t{hertz_normal::from_material(1.0, 0.2), {}, {}});
  p.state.f.setZero();
  const auto totals = hertz.accumulate(p.state, p.box, 0.01, 0);
  const double scale = p.state.f.cwiseAbs().maxCoeff();
  CHECK((p.state.f - field.grain_forces()).cwiseAbs().maxCoeff() < 1e-12 * scale);
  CHECK(totals.energy == doctest::Approx(field.energy()).epsilon(1e-12));
  CHECK(totals.contacts == field.totals().contacts);
  CHECK((totals.virial - field.totals().virial).norm() < 1e-12 * totals.virial.norm());
  CHECK(field.e_block() == doctest::Approx(field.grain_forces().squaredNorm()).epsilon(1e-12));
}

TEST_CASE("The auxiliary force obeys Newton's third law and adds w_E F + w_B (-grad E_block)") {
  auto p = testing::random_packing(50, 0.65, 5, 0.42);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  const double lambda = 37.0;
  field.set_lambda(lambda);
  p.state.f.setZero();
  const auto totals = field.accumulate(p.state, p.box, 0.01, 0);
  CHECK(totals.energy == doctest::Approx(field.energy()));
  const double scale = p.state.f.cwiseAbs().sum();
  REQUIRE(scale > 0.0);
  // Each pair contributes equal and opposite terms: the sum cancels to round-off.
  CHECK(p.state.f.rowwise().sum().norm() < 1e-13 * scale);
  CHECK(field.block_forces().rowwise().sum().norm() < 1e-13 * field.block_forces().cwiseAbs().sum());
  const coords expected = field.grain_forces() + lambda * field.block_forces();
  CHECK((p.state.f - expected).cwiseAbs().maxCoeff() < 1e-13 * expected.cwiseAbs().maxCoeff());
}

TEST_CASE("Balance diagnostics: a symmetric chain is blocked, a lone contact is not") {
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0)};
  s.resize({0, 0, 0, 0, 0});
  const lees_edwards_box box(30.0);
  // Grains 0-1-2 in a line, equal overlaps: the middle one is balanced, the ends are not.
  s.x.col(0) = vec3(10.0, 10.0, 10.0);
  s.x.col(1) = vec3(11.99, 10.0, 10.0);
  s.x.col(2) = vec3(13.98, 10.0, 10.0);
  s.x.col(3) = vec3(20.0, 20.0, 20.0);  // rattlers, far from everything
  s.x.col(4) = vec3(25.0, 20.0, 20.0);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  field.evaluate(s, box);
  REQUIRE(field.contacts().size() == 2);
  const double f = field.law().evaluate(0.01, 0.5).force;
  CHECK(field.mean_contact_force() == doctest::Approx(f));
  CHECK(field.grain_forces().col(1).norm() < 1e-14);
  CHECK(field.max_force_ratio() == doctest::Approx(1.0));
  CHECK(field.unbalanced_fraction() == doctest::Approx(2.0 / 5.0));
  CHECK(field.e_block() == doctest::Approx(2 * f * f));
  CHECK(field.contact_numbers() == std::vector<int>{1, 2, 1, 0, 0});
}

TEST_CASE("The curvature bound covers the largest eigenvalue of the mass-weighted Hessian") {
  // Dense Hessians by central differences of the analytic gradients, on a small packing.
  auto p = testing::random_packing(16, 0.65, 21, 0.2);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  const auto n = p.state.n();
  const double h = 1e-6;
  Eigen::MatrixXd he(3 * n, 3 * n), hb(3 * n, 3 * n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (int k = 0; k < 3; ++k) {
      const double x0 = p.state.x(k, a);
      p.state.x(k, a) = x0 + h;
      field.evaluate(p.state, p.box);
      const coords ge = -field.grain_forces(), gb = -field.block_forces();
      p.state.x(k, a) = x0 - h;
      field.evaluate(p.state, p.box);
      p.state.x(k, a) = x0;
      const auto col = 3 * a + k;
      he.col(col) = (ge + field.grain_forces()).reshaped() / (2 * h);
      hb.col(col) = (gb + field.block_forces()).reshaped() / (2 * h);
    }
  field.evaluate(p.state, p.box);
  Eigen::VectorXd inv_sqrt_m(3 * n);
  for (Eigen::Index a = 0; a < n; ++a) inv_sqrt_m.segment<3>(3 * a).setConstant(1.0 / std::sqrt(p.state.mass[a]));
  auto spectral_radius = [&](const Eigen::MatrixXd& m) {
    const Eigen::MatrixXd w = inv_sqrt_m.asDiagonal() * (0.5 * (m + m.transpose())) * inv_sqrt_m.asDiagonal();
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(w).eigenvalues().cwiseAbs().maxCoeff();
  };
  const double lam_e = spectral_radius(he);
  // Only the Gauss-Newton part 2 K^2 of Hess E_block is bounded; compare with that part.
  const double lam_gn = spectral_radius(2.0 * he * he);
  const double lam_b = spectral_radius(hb);
  MESSAGE("omega^2: E ", lam_e, " bound ", field.curvature_bound(1, 0), "; E_block ", lam_b, " (Gauss-Newton ", lam_gn,
          ") bound ", field.curvature_bound(0, 1));
  CHECK(lam_e <= field.curvature_bound(1.0, 0.0) * (1 + 1e-6));
  CHECK(lam_gn <= field.curvature_bound(0.0, 1.0) * (1 + 1e-6));
}

namespace {

// One listed pair at a time in list order with the law's own evaluate(): what the blocked,
// vectorised contact pass must reproduce bit for bit.
struct reference_pass {
  double energy = 0.0;
  Eigen::Matrix3d virial = Eigen::Matrix3d::Zero();
  coords force;
  std::vector<int> z;
  std::size_t contacts = 0;
};

reference_pass one_at_a_time(const auxiliary_field& field, const particle_state& s, const lees_edwards_box& box) {
  reference_pass r;
  r.force = coords::Zero(3, s.n());
  r.z.assign(static_cast<std::size_t>(s.n()), 0);
  const auto& list = field.list();
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (auto k = list.row_start()[static_cast<std::size_t>(i)]; k < list.row_start()[static_cast<std::size_t>(i) + 1]; ++k) {
      const auto j = static_cast<Eigen::Index>(list.neighbors()[static_cast<std::size_t>(k)]);
      const vec3 d = box.minimum_image(vec3(s.x.col(i) - s.x.col(j)));
      const double sum = s.radius[i] + s.radius[j];
      if (d.squaredNorm() >= sum * sum) continue;
      const double dist = std::sqrt(d.squaredNorm());
      const auto nr = field.law().evaluate(sum - dist, s.radius[i] * s.radius[j] / sum);
      const vec3 f = nr.force * vec3(d / dist);
      r.force.col(i) += f;
      r.force.col(j) -= f;
      r.energy += nr.energy;
      r.virial.noalias() += d * f.transpose();
      ++r.z[static_cast<std::size_t>(i)];
      ++r.z[static_cast<std::size_t>(j)];
      ++r.contacts;
    }
  return r;
}

}  // namespace

TEST_CASE("The blocked contact pass gives the bits of one contact at a time, on two and on four lanes") {
  auto p = testing::random_packing(400, 0.65, 9, 0.37);
  for (const bool wide : {false, true}) {
    auto field = auxiliary_field::from_material(1.0, 0.2);
    field.set_wide_lanes(wide);
    INFO("four lanes: " << field.wide_lanes());
    field.evaluate(p.state, p.box);
    REQUIRE(field.contacts().size() > 3 * 64);  // several full blocks and a partial one
    const auto ref = one_at_a_time(field, p.state, p.box);
    CHECK(field.contacts().size() == ref.contacts);
    CHECK(std::memcmp(&field.totals().energy, &ref.energy, sizeof(double)) == 0);
    CHECK(field.totals().virial == ref.virial);
    CHECK(field.grain_forces() == ref.force);
    CHECK(field.contact_numbers() == ref.z);
  }
}

TEST_CASE("Between list builds, listed images and wrapped grains give the bits of the minimum image") {
  // The contact pass subtracts each listed pair's image shift from the build instead of rounding
  // (image_shifts.hpp); a grain wrapped across a face since the build is rounded again.
  auto p = testing::random_packing(400, 0.65, 13, 0.37);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  field.evaluate(p.state, p.box);
  const auto builds = field.list().build_count();
  // A drift well inside the skin (0.2) that carries the grains near the faces across them.
  const vec3 drift(0.03, -0.02, 0.04);
  Eigen::Index wrapped = 0;
  for (Eigen::Index i = 0; i < p.state.n(); ++i) {
    const Eigen::Vector3i before = p.state.image.col(i);
    p.state.x.col(i) += drift;
    p.box.wrap(p.state.x.col(i), p.state.v.col(i), p.state.image.col(i));
    if (p.state.image.col(i) != before) ++wrapped;
  }
  REQUIRE(wrapped > 0);
  field.evaluate(p.state, p.box);
  REQUIRE(field.list().build_count() == builds);  // the same list: listed images are in use
  REQUIRE(field.list().images_fixed());
  const auto ref = one_at_a_time(field, p.state, p.box);
  CHECK(field.contacts().size() == ref.contacts);
  CHECK(std::memcmp(&field.totals().energy, &ref.energy, sizeof(double)) == 0);
  CHECK(field.totals().virial == ref.virial);
  CHECK(field.grain_forces() == ref.force);
}

TEST_CASE("A descent evaluation gives evaluate_energy's E and F_a bits and records nothing else") {
  auto p = testing::random_packing(400, 0.65, 9, 0.37);
  auto field = auxiliary_field::from_material(1.0, 0.2);
  field.evaluate_energy(p.state, p.box);
  const double e = field.energy(), mean = field.mean_contact_force(), max_force = field.max_grain_force();
  const double unbalanced = field.unbalanced_fraction(), e_block = field.e_block();
  const coords forces = field.grain_forces();
  const auto contacts = field.contacts().size();
  REQUIRE(contacts > 3 * 64);
  field.evaluate_descent(p.state, p.box);
  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; };
  CHECK(same_bits(e, field.totals().energy));
  CHECK(same_bits(mean, field.mean_contact_force()));
  CHECK(same_bits(max_force, field.max_grain_force()));
  CHECK(same_bits(e_block, field.e_block()));
  CHECK(field.unbalanced_fraction() == unbalanced);
  CHECK(field.grain_forces() == forces);
  CHECK(field.totals().contacts == contacts);
  // Nothing else: no contact records, contact numbers, virial or curvature bounds.
  CHECK(field.contacts().empty());
  CHECK(field.contact_numbers().empty());
  CHECK(field.totals().virial.isZero(0.0));
  CHECK(field.hessian_bound() == 0.0);
  CHECK(field.block_forces().isZero(0.0));
}
