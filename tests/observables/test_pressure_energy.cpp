// Pressure tensor of two overlapping grains against F d / V, its symmetry, its kinetic part,
// and the energies.
#include <doctest/doctest.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/pressure_tensor.hpp"

using namespace edwards;

namespace {

using law_t = granular_law<hertz_normal, no_damping, frictionless>;

// Two grains (radii 1 and 0.7) overlapping by delta along the unit vector n, grain 0 at x0,
// both moving with the streaming profile.
particle_state pair_along(const vec3& n, double delta, const vec3& x0, const lees_edwards_box& box) {
  particle_state s;
  s.species_table = {species::sphere("a", 1.0, 1.0), species::sphere("b", 0.7, 1.0)};
  s.resize({0, 1});
  s.x.col(0) = x0;
  s.x.col(1) = x0 + (1.7 - delta) * n;
  for (Eigen::Index i = 0; i < 2; ++i) {
    box.wrap(s.x.col(i), s.v.col(i), s.image.col(i));
    s.v.col(i) = vec3(0.0, box.streaming_velocity(s.x(2, i)), 0.0);  // at rest in the sheared frame
  }
  return s;
}

}  // namespace

TEST_CASE("Two overlapping grains at rest: sigma = F d n n^T / V, symmetric") {
  const vec3 n = vec3(1.0, -2.0, 0.5).normalized();
  const double delta = 0.02, d = 1.7 - delta;
  // The second case straddles the x and z faces of a sheared box: the virial uses the minimum image.
  const lees_edwards_box open_box(10.0), sheared(10.0, 0.1, 0.37);
  for (const auto& [box, x0] : {std::pair{open_box, vec3(5.0, 5.0, 5.0)}, std::pair{sheared, vec3(9.6, 5.0, 9.7)}}) {
    auto s = pair_along(n, delta, x0, box);
    if (box.shear_rate() > 0.0) CHECK((s.image(0, 1) == 1 && s.image(2, 1) == 1));
    pair_force_field<law_t> field(law_t{hertz_normal::from_material(1.0, 0.2), {}, {}}, 0.1);
    s.f.setZero();
    const auto totals = field.accumulate(s, box, 0.01, 0);
    REQUIRE(totals.contacts == 1);
    const double force = s.f.col(0).norm();
    const Eigen::Matrix3d sigma = measure_pressure_tensor(s, box, totals.virial);
    const Eigen::Matrix3d expected = force * d * n * n.transpose() / box.volume();
    CHECK((sigma - expected).norm() < 1e-12 * expected.norm());
    CHECK((sigma - sigma.transpose()).norm() < 1e-15 * sigma.norm());
    CHECK(sigma.trace() / 3.0 == doctest::Approx(force * d / (3.0 * box.volume())).epsilon(1e-12));

    pressure_tensor obs;
    obs.sample({s, box, &totals, 3, 0.3});
    const auto res = obs.result();
    const auto& row = res.at(0).values;
    CHECK(row(0, 5) == doctest::Approx(expected(1, 2)).epsilon(1e-12));
    CHECK(row(0, 6) == doctest::Approx(force * d / (3.0 * box.volume())).epsilon(1e-12));
  }
}

TEST_CASE("The kinetic part uses the velocity relative to the streaming profile") {
  const lees_edwards_box box(4.0, 0.5);
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 2.0)};
  s.resize({0, 0});
  s.x.col(0) = vec3(1.0, 1.0, 3.0);
  s.x.col(1) = vec3(2.0, 3.0, 1.0);
  s.v.col(0) = vec3(0.1, box.streaming_velocity(3.0) + 0.2, -0.3);
  s.v.col(1) = vec3(0.0, box.streaming_velocity(1.0), 0.0);  // on the profile: no contribution
  const vec3 vp(0.1, 0.2, -0.3);
  const Eigen::Matrix3d sigma = measure_pressure_tensor(s, box, Eigen::Matrix3d::Zero());
  const Eigen::Matrix3d expected = s.mass[0] * vp * vp.transpose() / box.volume();
  CHECK((sigma - expected).norm() < 1e-14);
  pressure_tensor obs;
  CHECK_THROWS_AS(obs.sample({s, box, nullptr, 0, 0.0}), std::invalid_argument);
}

TEST_CASE("Energies: elastic from the force totals, kinetic from the velocities") {
  const lees_edwards_box box(4.0, 0.5);
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 2.0)};
  s.resize({0, 0, 0, 0});
  for (Eigen::Index i = 0; i < 4; ++i) {
    s.x.col(i) = vec3(0.5, 0.5, 0.5 + static_cast<double>(i));
    s.v.col(i) = vec3(0.1, box.streaming_velocity(s.x(2, i)), 0.0);
    s.w.col(i) = vec3(0.0, 0.0, 2.0);
  }
  force_totals totals;
  totals.energy = 8.4e-4;
  const auto e = measure_energies(s, box, totals);
  const double m = s.mass[0], inertia = s.inertia[0];
  double expected_k = 0.0;
  for (Eigen::Index i = 0; i < 4; ++i) expected_k += 0.5 * m * s.v.col(i).squaredNorm();
  CHECK(e.elastic == 8.4e-4);
  CHECK(e.elastic_per_grain == doctest::Approx(2.1e-4));
  CHECK(e.kinetic == doctest::Approx(expected_k));
  CHECK(e.kinetic_peculiar == doctest::Approx(4 * 0.5 * m * 0.01));
  CHECK(e.kinetic_rotational == doctest::Approx(4 * 0.5 * inertia * 4.0));
  energy obs;
  obs.sample({s, box, &totals, 7, 0.7});
  const auto r = obs.result().at(0);
  CHECK(r.columns.size() == 5);
  CHECK(r.values(0, 1) == doctest::Approx(2.1e-4));
  CHECK(r.step.at(0) == 7);
  CHECK_THROWS_AS(obs.sample({s, box, nullptr, 8, 0.8}), std::invalid_argument);
}
