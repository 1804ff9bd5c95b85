// MSD and integrated response on grains moved by hand: exact values through periodic and
// Lees-Edwards crossings, the origin / lag-grid contract, and the balanced random signs.
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>

#include "edwards/observables/msd.hpp"
#include "edwards/observables/response.hpp"

using namespace edwards;

namespace {

// n_a grains of species "a" then n_b of "b", spread over a sheared box of side 5.
particle_state mixture(int n_a, int n_b) {
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 1.0), species::sphere("b", 0.3, 1.0)};
  std::vector<int> types(static_cast<std::size_t>(n_a), 0);
  types.insert(types.end(), static_cast<std::size_t>(n_b), 1);
  s.resize(types);
  for (Eigen::Index i = 0; i < s.n(); ++i)
    s.x.col(i) = vec3(0.37 * static_cast<double>(i) + 0.1, 4.9 - 0.29 * static_cast<double>(i), 0.41 * static_cast<double>(i) + 0.05);
  return s;
}

// Moves grain i by d in `pieces` equal steps, wrapping after each (so it may cross a face many
// times), while the box strains: the offset differs at every z crossing.
void move(particle_state& s, lees_edwards_box& box, Eigen::Index i, const vec3& d, int pieces = 7) {
  for (int p = 0; p < pieces; ++p) {
    s.x.col(i) += d / pieces;
    box.advance(0.3);
    box.wrap(s.x.col(i), s.v.col(i), s.image.col(i));
  }
}

double mean_of(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double sum = 0.0;
  for (std::size_t i = from; i < to; ++i) sum += v[i];
  return sum / static_cast<double>(to - from);
}

}  // namespace

TEST_CASE("MSD along x of grains carried across x and z faces many times is exact") {
  auto s = mixture(3, 2);
  lees_edwards_box box(5.0, 0.7, 0.2);
  msd m(10);
  m.add_origin({s, box, nullptr, 0, 0.0});
  // Displacements of several box lengths, with z and y motion crossing the sheared face too.
  const std::vector<double> dx = {12.3, -7.9, 0.4, 21.0, -16.6};
  for (Eigen::Index i = 0; i < s.n(); ++i)
    move(s, box, i, vec3(dx[static_cast<std::size_t>(i)], 3.1 * static_cast<double>(i), -11.7 + 4.0 * static_cast<double>(i)));
  CHECK(s.image.row(0).cwiseAbs().maxCoeff() >= 3);
  CHECK(s.image.row(2).cwiseAbs().maxCoeff() >= 2);
  m.sample({s, box, nullptr, 10, 1.0});
  const auto& rec = m.per_origin().at(0);
  REQUIRE(rec.samples() == 2);
  CHECK(rec.values(0, 0) == 0.0);
  CHECK(rec.values(1, 0) == doctest::Approx((dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]) / 3.0).epsilon(1e-12));
  CHECK(rec.values(1, 1) == doctest::Approx((dx[3] * dx[3] + dx[4] * dx[4]) / 2.0).epsilon(1e-12));
  CHECK(rec.step[1] == 10);
  CHECK(rec.time[1] == doctest::Approx(1.0));
  CHECK(rec.columns == std::vector<std::string>{"a", "b"});
}

TEST_CASE("MSD along z across the Lees-Edwards face is exact") {
  auto s = mixture(2, 2);
  lees_edwards_box box(5.0, 0.4, 0.9);
  msd m(1, 0, 2);
  m.add_origin({s, box, nullptr, 100, 3.0});
  const std::vector<double> dz = {-13.2, 6.1, 17.5, -0.8};
  for (Eigen::Index i = 0; i < s.n(); ++i) move(s, box, i, vec3(1.0, 2.0, dz[static_cast<std::size_t>(i)]), 9);
  m.sample({s, box, nullptr, 101, 3.5});
  const auto& v = m.per_origin().at(0).values;
  CHECK(v(1, 0) == doctest::Approx((dz[0] * dz[0] + dz[1] * dz[1]) / 2.0).epsilon(1e-12));
  CHECK(v(1, 1) == doctest::Approx((dz[2] * dz[2] + dz[3] * dz[3]) / 2.0).epsilon(1e-12));
}

TEST_CASE("MSD along y, the flow direction, is refused") {
  CHECK_THROWS_AS(msd(1, 0, 1), std::invalid_argument);
  CHECK_THROWS_AS(msd(0), std::invalid_argument);  // a zero sample interval
}

TEST_CASE("Origins share one lag grid; off-grid samples are ignored, a missed point throws") {
  auto s = mixture(2, 2);
  lees_edwards_box box(5.0);
  msd m(2, 3);  // lags 0, 2, 4 steps
  m.add_origin({s, box, nullptr, 0, 0.0});
  for (std::uint64_t step = 1; step <= 4; ++step) {
    for (Eigen::Index i = 0; i < s.n(); ++i) move(s, box, i, vec3(1.0, 0.0, 0.0), 1);  // unit step along x
    const observation obs{s, box, nullptr, step, 0.5 * static_cast<double>(step)};
    m.sample(obs);
    if (step == 2) m.add_origin(obs);  // second origin, also records its lag 0
  }
  m.sample({s, box, nullptr, 4, 2.0});  // a repeated sample is not recorded twice
  REQUIRE(m.origin_count() == 2);
  CHECK(m.per_origin()[0].samples() == 3);
  CHECK(m.per_origin()[1].samples() == 2);
  CHECK(m.common_lags() == 2);
  CHECK(m.lag_times() == std::vector<double>{0.0, 1.0});
  // Each grain moved 1 per step: B = lag^2 whatever the origin.
  CHECK(m.per_origin()[0].values(2, 0) == doctest::Approx(16.0));
  const Eigen::MatrixXd b = m.realisations(1);
  REQUIRE(b.rows() == 2);
  REQUIRE(b.cols() == 2);
  CHECK(b(0, 1) == doctest::Approx(4.0));
  CHECK(b(1, 1) == doctest::Approx(4.0));
  const auto aligned = m.per_origin_common();
  REQUIRE(aligned.size() == 2);
  CHECK(aligned[0].samples() == 2);
  CHECK(aligned[0].values.rows() == 2);
  CHECK(aligned[1].step == std::vector<long long>{0, 2});
  const auto res = m.result();
  REQUIRE(res.size() == 3);
  CHECK(res[0].name == "msd");
  CHECK(res[0].values(1, 0) == doctest::Approx(4.0));
  CHECK(res[2].name == "msd_origin_1");
  // Origin 1 is due at step 6 (lag 4); jumping to step 8 skips it.
  CHECK_THROWS_AS(m.sample({s, box, nullptr, 8, 4.0}), std::logic_error);
  m.reset();
  CHECK(m.origin_count() == 0);
  CHECK(m.result().front().samples() == 0);
}

TEST_CASE("Reordering the grains while an origin is open is detected") {
  auto s = mixture(2, 2);
  lees_edwards_box box(5.0);
  msd m(1);
  m.add_origin({s, box, nullptr, 0, 0.0});
  std::swap(s.id[0], s.id[1]);
  CHECK_THROWS_AS(m.sample({s, box, nullptr, 1, 0.1}), std::logic_error);
}

TEST_CASE("Signs are balanced per species, reproducible, and differ with seed and origin") {
  auto s = mixture(40, 31);
  const auto eps = balanced_signs(s, 42, 0);
  for (int t = 0; t < 2; ++t) {
    const auto members = s.members(t);
    int plus = 0, minus = 0, zero = 0;
    for (const auto i : members) {
      const double e = eps[static_cast<std::size_t>(i)];
      plus += e == 1.0;
      minus += e == -1.0;
      zero += e == 0.0;
    }
    CHECK(plus == minus);
    CHECK(zero == static_cast<int>(members.size() % 2));  // the odd species leaves one grain out
    CHECK(plus + minus + zero == static_cast<int>(members.size()));
  }
  CHECK(std::accumulate(eps.begin(), eps.end(), 0.0) == 0.0);
  CHECK(balanced_signs(s, 42, 0) == eps);
  CHECK(balanced_signs(s, 43, 0) != eps);
  CHECK(balanced_signs(s, 42, 1) != eps);

  // Keyed by grain id, not by storage position: reversing the grains reverses the signs.
  particle_state r = s;
  std::reverse(r.id.begin(), r.id.end());
  std::reverse(r.type.begin(), r.type.end());
  const auto eps_r = balanced_signs(r, 42, 0);
  CHECK(std::equal(eps.begin(), eps.end(), eps_r.rbegin()));

  // The response observable hands out the same signs for origin k.
  response chi(1e-3, 42);
  const lees_edwards_box box(5.0);
  chi.add_origin({s, box, nullptr, 0, 0.0});
  chi.add_origin({s, box, nullptr, 0, 0.0});
  CHECK(chi.signs(0) == eps);
  CHECK(chi.signs(1) == balanced_signs(s, 42, 1));
  CHECK_THROWS_AS((void)chi.signs(2), std::invalid_argument);
}

TEST_CASE("Grains displaced by exactly eps_i c give chi = c / f in each species") {
  auto s = mixture(6, 5);
  lees_edwards_box box(5.0, 0.3, 0.1);
  const double f = 2.5e-5, c = 13.0;  // c is several box lengths: crossings along x
  response chi(f, 7, 5);
  chi.add_origin({s, box, nullptr, 50, 1.0});
  const auto& eps = chi.signs(0);
  for (Eigen::Index i = 0; i < s.n(); ++i)
    move(s, box, i, vec3(eps[static_cast<std::size_t>(i)] * c, 0.7, -8.3));
  chi.sample({s, box, nullptr, 55, 1.5});
  const auto& v = chi.per_origin().at(0).values;
  REQUIRE(v.rows() == 2);
  CHECK(v(0, 0) == 0.0);
  CHECK(v(1, 0) == doctest::Approx(c / f).epsilon(1e-12));
  CHECK(v(1, 1) == doctest::Approx(c / f).epsilon(1e-12));
  CHECK(mean_of(chi.lag_times(), 1, 2) == doctest::Approx(0.5));
  CHECK_THROWS_AS(response(0.0, 1), std::invalid_argument);
}
