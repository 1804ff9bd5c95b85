// Replica exchange over the minima of a landscape with an exact answer: a circle of basins, each
// with its width (its prior weight) and the energy of its minimum; a member is a point of the
// circle, its energy that of the minimum its basin leads to, a move a uniform step along the
// circle. Every level must sample P(i) ~ width_i exp(-E_i / T) (the basin-volume measure over
// minima), pass the fluctuation check, and do so identically on 1 and 2 threads and across a
// restart. A ladder that cannot move fails the check. The ball move (analysis/ball_move.hpp) on the
// same circle must sample its own measure, P(i) ~ V_R(i) exp(-E_i / T), and fails without its
// reverse-move test.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "edwards/analysis/ball_move.hpp"
#include "edwards/analysis/replica_exchange.hpp"
#include "edwards/analysis/thermodynamics.hpp"
#include "edwards/core/rng.hpp"

using namespace edwards;

namespace {

// Basins [edge_i, edge_i+1) of the unit circle; the deepest one narrow, behind the others.
const std::vector<double> edges{0.0, 0.05, 0.25, 0.55, 1.0};
const std::vector<double> minima{0.0, 0.6, 1.0, 1.6};

struct basin_point {
  double x = 0.5;
  double step = 0.2;
  [[nodiscard]] int basin() const {
    int b = 0;
    while (b + 1 < static_cast<int>(minima.size()) && x >= edges[static_cast<std::size_t>(b) + 1]) ++b;
    return b;
  }
  [[nodiscard]] double energy() const { return minima[static_cast<std::size_t>(basin())]; }
  [[nodiscard]] basin_point propose(std::uint64_t seed, std::size_t /*level*/) const {
    const double u = counter_rng(seed).uniform4(0, 0, 0).u[0];
    basin_point p = *this;
    p.x = x + step * (2.0 * u - 1.0);
    p.x -= std::floor(p.x);
    return p;
  }
};
static_assert(exchange_member<basin_point>);

// A T-independent prior exp(h s_i) on the basins (the exchange's stress field, with s the
// basin's shear stress): every level must sample width_i exp(-E_i / T + h s_i).
const std::vector<double> stress{0.0, 1.0, -1.0, 0.5};
constexpr double field = 1.5;

struct tilted_point : basin_point {
  [[nodiscard]] double log_prior() const { return field * stress[static_cast<std::size_t>(basin())]; }
  [[nodiscard]] tilted_point propose(std::uint64_t seed, std::size_t level) const {
    return {basin_point::propose(seed, level)};
  }
};
static_assert(exchange_member<tilted_point>);

double exact_mean(double t, int moment, double h = 0.0) {
  double z = 0.0, e = 0.0;
  for (std::size_t i = 0; i < minima.size(); ++i) {
    const double w = (edges[i + 1] - edges[i]) * std::exp(-minima[i] / t + h * stress[i]);
    z += w;
    e += w * std::pow(minima[i], moment);
  }
  return e / z;
}

template <class P = basin_point>
replica_exchange<P> make(double step, unsigned threads, std::size_t ladders = 8) {
  const std::vector<double> t{0.15, 0.3, 0.6, 1.2};
  std::vector<std::vector<P>> l(ladders, std::vector<P>(t.size()));
  for (std::size_t a = 0; a < ladders; ++a)
    for (auto& m : l[a]) {
      m.x = 0.6 + 0.04 * static_cast<double>(a);  // every walker starts in basin 3
      m.step = step;
    }
  return {t, std::move(l), 7, threads};
}

// Mean and variance per level over sweeps [from, to), with the error of the mean over ladders.
template <class M>
std::vector<energy_level> measure(replica_exchange<M>& rx, int from, int to) {
  const auto levels = rx.temperatures().size(), ladders = rx.ladders().size();
  std::vector<std::vector<double>> sum(levels, std::vector<double>(ladders, 0.0)), sum2 = sum;
  for (int s = 0; s < to; ++s) {
    rx.sweep();
    if (s < from) continue;
    for (std::size_t l = 0; l < ladders; ++l)
      for (std::size_t k = 0; k < levels; ++k) {
        const double e = rx.member(l, k).energy();
        sum[k][l] += e;
        sum2[k][l] += e * e;
      }
  }
  std::vector<energy_level> out;
  const double n = to - from;
  for (std::size_t k = 0; k < levels; ++k) {
    double m = 0.0, m2 = 0.0, mm = 0.0, vv = 0.0;
    std::vector<double> means(ladders), vars(ladders);
    for (std::size_t l = 0; l < ladders; ++l) {
      means[l] = sum[k][l] / n;
      vars[l] = sum2[k][l] / n - means[l] * means[l];
      m += means[l] / static_cast<double>(ladders);
      m2 += vars[l] / static_cast<double>(ladders);
    }
    for (std::size_t l = 0; l < ladders; ++l) {
      mm += (means[l] - m) * (means[l] - m);
      vv += (vars[l] - m2) * (vars[l] - m2);
    }
    const double d = static_cast<double>(ladders) * static_cast<double>(ladders - 1);
    out.push_back({rx.temperatures()[k], {m, std::sqrt(mm / d)}, {m2, std::sqrt(vv / d)}});
  }
  return out;
}

// The ball move on a circle of basins whose minima sit off-centre, so that the R-ball about a
// minimum overlaps its neighbour's basin (the chain can move) and, for the wide last basin, is
// not all inside its own (V_R differs from the basin's width: 0.35 against 0.55).
const std::vector<double> ball_edges{0.0, 0.05, 0.25, 0.45, 1.0};
const std::vector<double> ball_minima_at{0.025, 0.15, 0.35, 0.6};
constexpr double ball_radius = 0.2;

double circle_distance(double a, double b) {
  const double d = std::abs(a - b) - std::floor(std::abs(a - b));
  return std::min(d, 1.0 - d);
}

struct ball_point {
  double x = 0.6;
  bool reverse_test = true;
  bool refused = false;
  [[nodiscard]] std::size_t basin() const {
    std::size_t b = 0;
    while (b + 1 < minima.size() && x >= ball_edges[b + 1]) ++b;
    return b;
  }
  [[nodiscard]] double minimum_at() const { return ball_minima_at[basin()]; }
  [[nodiscard]] double energy() const { return refused ? std::numeric_limits<double>::infinity() : minima[basin()]; }
  [[nodiscard]] ball_point propose(std::uint64_t seed, std::size_t /*level*/) const {
    ball_point p = *this;
    p.x = minimum_at() + ball_radius * ball_move::unit_ball_point(seed, 0, 1)[0];
    p.x -= std::floor(p.x);
    const double back = reverse_test ? circle_distance(x, p.minimum_at()) : 0.0;
    p.refused = !ball_move::admissible(circle_distance(p.x, p.minimum_at()), back, ball_radius);
    return p;
  }
};
static_assert(exchange_member<ball_point>);

double ball_exact_mean(double t) {
  double z = 0.0, e = 0.0;
  for (std::size_t i = 0; i < minima.size(); ++i) {
    const double lo = std::max(ball_edges[i], ball_minima_at[i] - ball_radius);
    const double hi = std::min(ball_edges[i + 1], ball_minima_at[i] + ball_radius);
    const double w = (hi - lo) * std::exp(-minima[i] / t);
    z += w;
    e += w * minima[i];
  }
  return e / z;
}

replica_exchange<ball_point> make_ball(bool reverse_test, unsigned threads) {
  const std::vector<double> t{0.15, 0.3, 0.6, 1.2};
  std::vector<std::vector<ball_point>> l(8, std::vector<ball_point>(t.size(), ball_point{0.6, reverse_test}));
  return {t, std::move(l), 11, threads};
}

}  // namespace

TEST_CASE("the ball move samples V_R(J) exp(-E / T) exactly, and not without its reverse-move test") {
  auto rx = make_ball(true, 2);
  const auto levels = measure(rx, 1000, 21000);
  for (const auto& lv : levels) {
    INFO("T = " << lv.temperature << ": <E> = " << lv.mean.value << " +- " << lv.mean.error << ", exact "
                << ball_exact_mean(lv.temperature) << "; the basin-volume measure " << exact_mean(lv.temperature, 1));
    CHECK(std::abs(lv.mean.value - ball_exact_mean(lv.temperature)) < 4.0 * lv.mean.error + 1e-3);
    CHECK(lv.mean.error < 0.02);
  }
  for (const auto& c : check_fluctuations(levels)) CHECK(std::abs(c.ratio.value - 1.0) < 0.25);
  // The hottest level tells the two measures apart (V_R = 0.35 against the basin's 0.55).
  CHECK(std::abs(levels.back().mean.value - exact_mean(levels.back().temperature, 1)) > 8.0 * levels.back().mean.error);
  // Without the reverse test the chain leaves the wide basin too often: its weight comes out low.
  auto biased = make_ball(false, 2);
  const auto wrong = measure(biased, 1000, 21000);
  double worst = 0.0;
  for (const auto& lv : wrong) worst = std::max(worst, std::abs(lv.mean.value - ball_exact_mean(lv.temperature)) / lv.mean.error);
  CHECK(worst > 8.0);
}

TEST_CASE("replica exchange samples the basin-volume measure over minima") {
  auto rx = make(0.2, 1);
  const auto levels = measure(rx, 1000, 21000);
  for (const auto& lv : levels) {
    INFO("T = " << lv.temperature << ": <E> = " << lv.mean.value << " +- " << lv.mean.error << ", exact "
                << exact_mean(lv.temperature, 1));
    CHECK(std::abs(lv.mean.value - exact_mean(lv.temperature, 1)) < 4.0 * lv.mean.error + 1e-3);
    CHECK(lv.mean.error < 0.02);
    const double var = exact_mean(lv.temperature, 2) - std::pow(exact_mean(lv.temperature, 1), 2);
    CHECK(std::abs(lv.variance.value - var) < 4.0 * lv.variance.error + 2e-3);
  }
  // Equilibrium: d<E>/dT = Var / T^2 at every level, within the errors.
  for (const auto& c : check_fluctuations(levels)) {
    INFO("T = " << c.temperature << ": ratio " << c.ratio.value << " +- " << c.ratio.error);
    CHECK(std::abs(c.ratio.value - 1.0) < 0.25);
  }
  // The cold walkers reached the deep narrow basin only through the ladder: swaps were accepted
  // and walkers went from one end to the other.
  const auto& r = rx.record();
  for (const auto& s : r.swaps) CHECK(s.rate() > 0.2);
  std::uint64_t traversals = 0;
  for (auto t : r.traversals) traversals += t;
  CHECK(traversals > 100);
  CHECK(r.moves[0].rate() > 0.0);
  CHECK(r.moves[0].rate() < r.moves[3].rate());
}

TEST_CASE("replica exchange with a T-independent prior samples prior x exp(-E / T), and the swaps stay exact") {
  auto rx = make<tilted_point>(0.2, 2);
  const auto levels = measure(rx, 1000, 21000);
  for (const auto& lv : levels) {
    INFO("T = " << lv.temperature << ": <E> = " << lv.mean.value << " +- " << lv.mean.error << ", exact "
                << exact_mean(lv.temperature, 1, field) << ", without the prior " << exact_mean(lv.temperature, 1));
    CHECK(std::abs(lv.mean.value - exact_mean(lv.temperature, 1, field)) < 4.0 * lv.mean.error + 1e-3);
    CHECK(lv.mean.error < 0.02);
  }
  // The prior changes the measure (an exchange that ignored it would sample the flat one) ...
  const auto& hot = levels.back();
  CHECK(std::abs(hot.mean.value - exact_mean(hot.temperature, 1)) > 8.0 * hot.mean.error);
  // ... and, being independent of T, leaves the fluctuation relation d<E>/dT = Var / T^2 exact.
  for (const auto& c : check_fluctuations(levels)) CHECK(std::abs(c.ratio.value - 1.0) < 0.25);
}

TEST_CASE("replica exchange that cannot move fails the fluctuation check") {
  auto rx = make(0.0, 1);  // every trial is its own start: the ladder keeps the start's basin
  const auto levels = measure(rx, 100, 2100);
  int inconsistent = 0;
  for (const auto& c : check_fluctuations(levels)) inconsistent += c.consistent ? 0 : 1;
  CHECK(inconsistent > 0);
  for (const auto& lv : levels) CHECK(lv.mean.value == doctest::Approx(1.6));
}

TEST_CASE("replica exchange: identical on 1 and 2 threads, and across a restart") {
  auto one = make(0.2, 1, 3);
  auto two = make(0.2, 2, 3);
  for (int s = 0; s < 400; ++s) one.sweep(), two.sweep();
  CHECK(one.record() == two.record());
  for (std::size_t l = 0; l < 3; ++l)
    for (std::size_t k = 0; k < 4; ++k) CHECK(one.member(l, k).x == two.member(l, k).x);
  // Stop after 200 sweeps, rebuild from the members and the record, continue.
  auto first = make(0.2, 2, 3);
  for (int s = 0; s < 200; ++s) first.sweep();
  replica_exchange<basin_point> resumed(first.temperatures(), first.ladders(), 7, first.record(), 1);
  for (int s = 0; s < 200; ++s) resumed.sweep();
  CHECK(resumed.record() == one.record());
  for (std::size_t l = 0; l < 3; ++l)
    for (std::size_t k = 0; k < 4; ++k) CHECK(resumed.member(l, k).x == one.member(l, k).x);
  CHECK_THROWS_AS((replica_exchange<basin_point>({1.0, 0.5}, {{basin_point{}, basin_point{}}}, 1)), std::invalid_argument);
  CHECK_THROWS_AS((replica_exchange<basin_point>({0.5, 1.0}, {{basin_point{}}}, 1)), std::invalid_argument);
}
