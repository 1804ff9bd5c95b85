// Newton's third law and the torque rule on a random dense packing with friction and shear.
#include <doctest/doctest.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/core/rng.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "small_packing.hpp"

using namespace edwards;

TEST_CASE("Forces sum to zero and torques follow -R n x F_t on a sheared frictional packing") {
  const auto& pk = testing::small_packing();
  particle_state s = pk.state;
  // A full period of strain: the offset is back to zero (the packing was made at zero offset) but
  // the images move, so cross-boundary pairs see the velocity jump.
  lees_edwards_box box(pk.box.length(), 1e-2, 1.0);
  // Random velocities and spins so that every part of the law is active.
  const counter_rng rng(3);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    const auto a = rng.normal4(0, static_cast<std::uint64_t>(i), 0);
    const auto b = rng.normal4(1, static_cast<std::uint64_t>(i), 0);
    s.v.col(i) = 1e-3 * vec3(a.z[0], a.z[1], a.z[2]);
    s.w.col(i) = 1e-3 * vec3(b.z[0], b.z[1], b.z[2]);
  }
  contact_parameters p;
  p.friction = 0.3;
  p.damping = "viscoelastic";
  with_contact_law(p, [&](auto law) {
    pair_force_field<decltype(law)> field(law, 0.2);
    s.f.setZero();
    s.torque.setZero();
    // Two steps so that the tangential springs are loaded.
    field.accumulate(s, box, 0.1, 0);
    s.f.setZero();
    s.torque.setZero();
    const auto t = field.accumulate(s, box, 0.1, 1);
    REQUIRE(t.contacts > 100);
    const vec3 total = s.f.rowwise().sum();
    const double scale = s.f.colwise().norm().maxCoeff();
    CHECK(total.norm() < 1e-13 * scale * static_cast<double>(s.n()));

    // Angular momentum: a pair contributes r_ij x F_ij to the orbital part (the axial vector of the
    // virial) and -(R_i + R_j) n x F_t to the spins, so the two cancel up to -delta n x F_t. With
    // overlaps below 3% of the smaller radius, delta / (R_i + R_j) < 1.5%: the residual must stay
    // below 2% of the summed torque magnitudes. A wrong sign or lever arm breaks this by ~100%.
    const auto& w = t.virial;
    const vec3 orbital(w(1, 2) - w(2, 1), w(2, 0) - w(0, 2), w(0, 1) - w(1, 0));
    const vec3 spin = s.torque.rowwise().sum();
    const double magnitude = s.torque.colwise().norm().sum();
    REQUIRE(magnitude > 0.0);
    CHECK((spin + orbital).norm() < 0.02 * magnitude);
    CHECK(pk.report.max_overlap < 0.03);
    return 0;
  });
}
