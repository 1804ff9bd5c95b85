// Why the replica exchange over blocked states does not equilibrate its cold levels (docs/tutorial.md
// 4c, "Why the cold levels age"): the map x0 -> J(x0) of its members (FIRE from x0) is chaotic for
// the random configurations the chain's x0 are. Displacing every coordinate of such an x0 by
// 1e-5 of the smaller radius already ends in another blocked state (|dE| / E of tens of per cent),
// so a Metropolis move of x0 is in effect an independent draw of J, accepted at a cold level only
// when the draw happens to be as low in E: an independence sampler, whose acceptance falls
// exponentially with 1 / T*. From x0 near a blocked state (x0 = J itself, or a sheared state) the
// same perturbations keep J: there the basins are compact. Measured, not assumed: if a change to
// FIRE or to the member made the map smooth, this test fails and the tutorial must be revised.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/packing.hpp"
#include "exchange_chain.hpp"

using namespace edwards;
using namespace edwards::population_detail;

namespace {

double max_displacement(const lees_edwards_box& box, const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  double m = 0.0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) m = std::max(m, box.minimum_image(vec3(a.col(i) - b.col(i))).norm());
  return m;
}

// Of `samples` perturbations of x0 by d r_min N(0, 1) per coordinate, how many keep J (every
// grain within 1e-3 r_min of J(x0)); refused trials do not count.
struct kept {
  int same = 0, mapped = 0;
};

kept probe(const chain_setup& c, const Eigen::Matrix3Xd& x0, double d, int samples, std::mt19937_64& gen) {
  const double r = c.grains.radius.minCoeff();
  const blocked_member m0(c, 0, x0);
  REQUIRE(std::isfinite(m0.energy()));
  std::normal_distribution<double> normal;
  kept k;
  for (int s = 0; s < samples; ++s) {
    Eigen::Matrix3Xd x1 = x0;
    for (Eigen::Index i = 0; i < x1.size(); ++i) x1.data()[i] += d * r * normal(gen);
    const blocked_member m1(c, 0, x1);
    if (!std::isfinite(m1.energy())) continue;
    ++k.mapped;
    if (max_displacement(c.box[0], m0.blocked().state().x, m1.blocked().state().x) < 1e-3 * r) ++k.same;
  }
  return k;
}

}  // namespace

TEST_CASE("the FIRE map of the exchange's members is chaotic from random x0 and stable near a blocked state") {
  packing_parameters pp;  // the reproduction's packing: 200 grains at 10 MPa
  pp.seed = 3;
  const auto pk = prepare_packing(pp);
  REQUIRE(pk.report.converged);
  io::loaded_packing packing;
  packing.state = pk.state;
  packing.box = pk.box;
  population_parameters p;
  const auto c = make_setup(p, packing, "random", 1);
  std::mt19937_64 gen(7);

  int chaotic_same = 0, chaotic_mapped = 0, stable_same = 0, stable_mapped = 0;
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    const Eigen::Matrix3Xd x0 = random_configuration(packing.state, c->box[0], 1000 + seed).x;
    const blocked_member j(*c, 0, x0);
    if (!std::isfinite(j.energy())) continue;
    const auto far = probe(*c, x0, 1e-5, 4, gen);
    const auto near = probe(*c, j.blocked().state().x, 1e-5, 4, gen);
    MESSAGE("random x0 " << seed << ": J kept by " << far.same << " of " << far.mapped
                         << " perturbations of 1e-5 r; from x0 = J: " << near.same << " of " << near.mapped);
    chaotic_same += far.same;
    chaotic_mapped += far.mapped;
    stable_same += near.same;
    stable_mapped += near.mapped;
  }
  const auto sheared = probe(*c, packing.state.x, 1e-5, 4, gen);  // the packing itself: a blocked state
  stable_same += sheared.same;
  stable_mapped += sheared.mapped;
  REQUIRE(chaotic_mapped >= 4);
  REQUIRE(stable_mapped >= 6);
  // Measured (seeds above and 3 other x0): 0 of 6 kept from random x0 at 1e-7 .. 1e-2 r, 6 of 6
  // from x0 = J or a sheared state up to 1e-4 r.
  CHECK(chaotic_same <= chaotic_mapped / 4);
  CHECK(stable_same == stable_mapped);
}
