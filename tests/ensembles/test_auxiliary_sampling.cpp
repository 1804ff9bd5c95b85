// Sampling correctness of the auxiliary-model Langevin sampler: equipartition at the sampling
// temperature theta, and the configurational distribution exp(-E/T* - E_block/T_aux) compared
// with an independent Metropolis Monte Carlo sampler written here from the definitions.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "edwards/contact/hertz.hpp"
#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "relaxed_packing.hpp"

using namespace edwards;

namespace {

struct estimate {
  double mean, error;
};

// Batch means: the error of the mean from the scatter of `batches` consecutive block averages,
// valid when a block is much longer than the autocorrelation time (checked by the caller's choice
// of run length; 40 blocks of >= 1000 correlation-free samples here).
estimate batch_means(const std::vector<double>& x, int batches = 40) {
  const auto len = x.size() / static_cast<std::size_t>(batches);
  std::vector<double> means(static_cast<std::size_t>(batches), 0.0);
  for (int b = 0; b < batches; ++b) {
    for (std::size_t k = 0; k < len; ++k) means[static_cast<std::size_t>(b)] += x[static_cast<std::size_t>(b) * len + k];
    means[static_cast<std::size_t>(b)] /= static_cast<double>(len);
  }
  double mean = 0.0, var = 0.0;
  for (double m : means) mean += m;
  mean /= batches;
  for (double m : means) var += (m - mean) * (m - mean);
  var /= (batches - 1);
  return {mean, std::sqrt(var / batches)};
}

// E and E_block straight from the definitions, all pairs, minimum image: the Monte Carlo oracle
// shares only the Hertz law (tested against its closed form elsewhere) with the sampler.
struct energies {
  double e = 0.0, e_block = 0.0;
};
energies direct_energies(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box,
                         const hertz_normal& law) {
  const auto n = x.cols();
  coords f = coords::Zero(3, n);
  energies out;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const vec3 r = box.minimum_image(vec3(x.col(i) - x.col(j)));
      const double d = r.norm();
      const double sum = radius[i] + radius[j];
      if (d >= sum) continue;
      const auto nr = law.evaluate(sum - d, radius[i] * radius[j] / sum);
      out.e += nr.energy;
      f.col(i) += nr.force * r / d;
      f.col(j) -= nr.force * r / d;
    }
  out.e_block = f.squaredNorm();
  return out;
}

}  // namespace

TEST_CASE("Equipartition: m <v_x^2> = theta for both species") {
  // A jammed packing at T* = 1e-5, T_aux = 1e-8: theta = 1e-8, weights w_E = 1e-3, w_B = 1.
  auto p = testing::relaxed_packing(24, 0.70, 5);
  auxiliary_langevin_parameters par;
  par.t_star = 1e-5;
  par.t_aux = 1e-8;
  par.dt = 0.05;
  par.gamma = 1.0;
  auxiliary_langevin s(p.state, p.box, auxiliary_field(), par);
  s.draw_velocities(2);
  for (int k = 0; k < 2000; ++k) s.step();  // 100 / gamma: the bath has long forgotten the start
  // One sample per step and species: m v_x^2 averaged over the 12 grains of the species. The O
  // step decorrelates v at rate gamma = 1, so 40000 steps (2000 time units) hold ~2000
  // independent samples per degree of freedom, and the mean of 12 x 2000 has ~1.3% error;
  // the batch-means error below measures it.
  const long steps = 40000;
  std::vector<double> large, small;
  large.reserve(steps);
  small.reserve(steps);
  for (long k = 0; k < steps; ++k) {
    s.step();
    double sum[2] = {0.0, 0.0};
    for (Eigen::Index i = 0; i < s.state().n(); ++i)
      sum[s.state().type[static_cast<std::size_t>(i)]] += s.state().mass[i] * s.state().v(0, i) * s.state().v(0, i);
    large.push_back(sum[0] / 12.0 / s.sampling_temperature());
    small.push_back(sum[1] / 12.0 / s.sampling_temperature());
  }
  REQUIRE(s.clamped_steps() == 0);
  // BAOAB's kinetic temperature is off by O((h omega)^2 / 4); omega^2 <= the curvature bound.
  const double bias = 0.25 * par.dt * par.dt * s.field().curvature_bound();
  for (const auto& series : {large, small}) {
    const auto est = batch_means(series);
    MESSAGE("m <v_x^2> / theta = ", est.mean, " +- ", est.error, " (bias allowance ", bias, ")");
    CHECK(est.error < 0.03);  // the run is long enough for the claimed precision
    CHECK(std::abs(est.mean - 1.0) < 4.0 * est.error + bias);
  }
}

TEST_CASE("Configurational averages agree with Metropolis Monte Carlo of exp(-E/T* - E_block/T_aux)") {
  // Six grains (three of each size) in a periodic cube of side 4.2 > 2 max(R_i + R_j) = 4, so a pair
  // touches through one image only and E, E_block are smooth. Temperatures make both terms matter:
  // a typical overlap delta ~ 0.15 costs E ~ 4e-3 ~ T* and E_block ~ 1e-2 ~ T_aux.
  auto p = testing::random_packing(6, 0.23, 9);
  REQUIRE(p.box.length() > 4.0);
  const double t_star = 4e-3, t_aux = 1e-2;
  const hertz_normal law = hertz_normal::from_material(1.0, 0.2);

  // Langevin.
  auxiliary_langevin_parameters par;
  par.t_star = t_star;
  par.t_aux = t_aux;
  par.dt = 0.05;
  par.gamma = 0.5;
  auxiliary_langevin s(p.state, p.box, auxiliary_field(law), par);
  s.draw_velocities(1);
  for (int k = 0; k < 20000; ++k) s.step();
  std::vector<double> ld_e, ld_b, ld_free;
  const long ld_steps = 800000;
  for (long k = 0; k < ld_steps; ++k) {
    s.step();
    if (k % 4 != 0) continue;
    ld_e.push_back(s.energy());
    ld_b.push_back(s.e_block());
    ld_free.push_back(s.field().contacts().empty() ? 1.0 : 0.0);
  }
  REQUIRE(s.clamped_steps() == 0);

  // Metropolis: single-grain moves uniform in a cube of half-width 0.4, target exp(-E/T* - E_block/T_aux).
  coords x = p.state.x;
  const counter_rng rng(77);
  auto current = direct_energies(x, p.state.radius, p.box, law);
  auto action = [&](const energies& e) { return e.e / t_star + e.e_block / t_aux; };
  std::vector<double> mc_e, mc_b, mc_free;
  long accepted = 0, moves = 0;
  const long sweeps = 400000;
  for (long sweep = 0; sweep < sweeps; ++sweep) {
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      const auto u = rng.uniform4(static_cast<std::uint64_t>(sweep), static_cast<std::uint64_t>(i), rng_stream::packing);
      const vec3 old = x.col(i);
      x.col(i) += 0.8 * vec3(u.u[0] - 0.5, u.u[1] - 0.5, u.u[2] - 0.5);
      const auto trial = direct_energies(x, p.state.radius, p.box, law);
      ++moves;
      if (u.u[3] < std::exp(action(current) - action(trial))) {
        current = trial;
        ++accepted;
      } else {
        x.col(i) = old;
      }
    }
    if (sweep < 2000) continue;
    mc_e.push_back(current.e);
    mc_b.push_back(current.e_block);
    mc_free.push_back(current.e == 0.0 ? 1.0 : 0.0);
  }
  MESSAGE("MC acceptance ", double(accepted) / double(moves));

  struct quantity {
    std::string name;
    const std::vector<double>& ld;
    const std::vector<double>& mc;
  };
  for (const quantity& q : {quantity{"<E>", ld_e, mc_e}, quantity{"<E_block>", ld_b, mc_b},
                            quantity{"P(no contact)", ld_free, mc_free}}) {
    const auto a = batch_means(q.ld), b = batch_means(q.mc);
    const double sigma = std::hypot(a.error, b.error);
    MESSAGE(q.name, ": Langevin ", a.mean, " +- ", a.error, ", Monte Carlo ", b.mean, " +- ", b.error);
    // 4 sigma: a false alarm has probability 6e-5; BAOAB's configurational bias O((h omega)^2)
    // ~ 1e-3 relative is far below sigma (a few percent).
    CHECK(sigma < 0.05 * std::abs(b.mean));  // precise enough to mean something
    CHECK(std::abs(a.mean - b.mean) < 4.0 * sigma);
  }
  // Power of the test: run with the E_block weight off by 25% (T_aux / 1.25 in the Langevin run
  // only, theta unchanged), <E> and <E_block> fail by more than 6 sigma (checked when written).
}
