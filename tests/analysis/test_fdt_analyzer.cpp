#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "edwards/analysis/fdt_analyzer.hpp"
#include "edwards/core/rng.hpp"

using namespace edwards;

namespace {

// Synthetic data with a known answer. Per component, N particles in 1-D, overdamped Langevin at
// temperature T with mobility mu, plus a fast "rattling" coordinate y (Ornstein-Uhlenbeck,
// variance s2, time tau) that does not respond to the force. Both are sampled exactly, so
//     B(t)   = 2 mu T t + 2 s2 (1 - exp(-t / tau)),   chi(t) = mu t,
// and the local slope dB/dchi = 2 T + (2 s2 / (mu tau)) exp(-t / tau) tends to 2 T.
// B is measured on an unperturbed run; chi either on a perturbed run with its own noise
// (direct estimator <eps x> / f, noisy) or as the twin-run difference (exact, noise cancels).
struct species_model {
  const char* name;
  double T, mu, s2, tau;
};
struct synth {
  int R = 20, N = 100, K = 51;
  double dt = 0.2, f = 0.5;
  bool twin = false;
};

fdt_data synthesize(const std::vector<species_model>& species, const synth& o, std::uint64_t seed) {
  const counter_rng rng(seed);
  fdt_data d;
  for (int k = 0; k < o.K; ++k) d.lag.push_back(k * o.dt);
  for (std::size_t c = 0; c < species.size(); ++c) {
    const auto& s = species[c];
    fdt_component_data cd{s.name, Eigen::MatrixXd::Zero(o.R, o.K), Eigen::MatrixXd::Zero(o.R, o.K)};
    const double a = std::exp(-o.dt / s.tau), b = std::sqrt(s.s2 * (1.0 - a * a));
    const double kick = std::sqrt(2.0 * s.mu * s.T * o.dt);
    for (int r = 0; r < o.R; ++r) {
      const auto stream = static_cast<std::uint64_t>(r) * 16 + c;
      for (int i = 0; i < o.N; ++i) {
        const double eps = i % 2 == 0 ? 1.0 : -1.0;  // balanced: no net force
        const auto grain = static_cast<std::uint64_t>(i);
        const auto z0 = rng.normal4(0, grain, stream);
        double x = 0.0, y = std::sqrt(s.s2) * z0.z[0], xp = 0.0, yp = std::sqrt(s.s2) * z0.z[1];
        const double y0 = y, yp0 = yp;
        for (int k = 1; k < o.K; ++k) {
          const auto z = rng.normal4(static_cast<std::uint64_t>(k), grain, stream);
          x += kick * z.z[0];
          y = a * y + b * z.z[1];
          xp += s.mu * o.f * eps * o.dt + kick * z.z[2];
          yp = a * yp + b * z.z[3];
          const double dx = x + y - y0;
          cd.correlation(r, k) += dx * dx / o.N;
          const double response = o.twin ? s.mu * o.f * eps * k * o.dt  // x^pert - x^unpert, same noise
                                         : xp + yp - yp0;
          cd.response(r, k) += eps * response / (o.f * o.N);
        }
      }
    }
    d.components.push_back(std::move(cd));
  }
  return d;
}

const species_model small{"small", 1.0, 1.0, 0.5, 0.3};
const species_model large{"large", 1.0, 0.5, 0.5, 0.3};

}  // namespace

TEST_CASE("recovers T for two mobilities; jackknife error matches the scatter over repeats") {
  // M independent data sets. Tolerances:
  //  - each T_eff within 5 of its own jackknife sigmas of T = 1. The window comes from the
  //    automatic rule; there the transient's excess slope is < 1e-6 of 2T and the bias from the
  //    noisy chi is ~0.1 % against a ~7 % error. 5 rather than 4 sigma: (T - 1) / sigma_jk is
  //    Student-t like with R - 1 = 19 dof (the error is itself estimated), P(|t| > 5) ~ 1e-4,
  //    so 3 M = 48 such checks fail with probability ~ 0.5 %;
  //  - the mean over M within 4 sd / sqrt(M) of T (bias check);
  //  - sd over repeats / mean jackknife error in [1/2, 2]: with M = 16 the sd is known to
  //    1/sqrt(2 (M - 1)) = 18 %, so a factor 2 is more than 4 of those.
  // (The "settled" flag is not asserted here: with noise alone it is false in ~0.3 % of
  // analyses by construction; the noise-free tests below check it.)
  const synth o;
  const int M = 16;
  const fdt_analyzer an;
  std::vector<double> t_small, jk_small, t_large, jk_large;
  for (int m = 0; m < M; ++m) {
    const auto res = an.analyze(synthesize({small, large}, o, 1000 + static_cast<std::uint64_t>(m)));
    for (const char* name : {"small", "large"}) {
      const auto& c = res.component(name);
      CAPTURE(name);
      CAPTURE(m);
      // The headline window is the fixed late one; the automatic one lies inside it.
      CHECK_FALSE(c.window.automatic);
      CHECK(c.window.t_min == doctest::Approx(0.5 * o.dt * (o.K - 1)).epsilon(0.02));
      CHECK(c.automatic_window.automatic);
      CHECK(c.automatic_window.t_min >= 0.5 * o.dt * (o.K - 1) - 1e-12);
      CHECK(std::abs(c.temperature.value - 1.0) < 5.0 * c.temperature.error);
    }
    t_small.push_back(res.component("small").temperature.value);
    jk_small.push_back(res.component("small").temperature.error);
    t_large.push_back(res.component("large").temperature.value);
    jk_large.push_back(res.component("large").temperature.error);
    // Same T, different mobility: ratio 1 within 5 jackknife sigmas (as above).
    const auto ratio_sl = res.temperature_ratio("small", "large");
    CHECK(std::abs(ratio_sl.value - 1.0) < 5.0 * ratio_sl.error);
  }
  for (const auto* v : {&t_small, &t_large}) {
    const auto& t = *v;
    const auto& jk = v == &t_small ? jk_small : jk_large;
    const double spread = std::sqrt(variance(t));
    const double jk_mean = mean(jk);
    MESSAGE("T_eff over repeats: mean " << mean(t) << ", sd " << spread << ", mean jackknife error " << jk_mean);
    CHECK(std::abs(mean(t) - 1.0) < 4.0 * spread / std::sqrt(double(M)));
    CHECK(spread / jk_mean > 0.5);
    CHECK(spread / jk_mean < 2.0);
  }
}

TEST_CASE("different temperatures are detected, ratio near its true value") {
  // T_hot = 2: the ratio 1/2 has a jackknife error ~0.05, so it lies ~10 sigma from 1 and the
  // "> 3 sigma" detection has no practical chance of missing (a 1.5 contrast would miss ~10 %).
  const species_model hot{"hot", 2.0, 1.0, 0.5, 0.3};
  const auto res = fdt_analyzer{}.analyze(synthesize({small, hot}, synth{}, 77));
  const auto r = res.temperature_ratio("small", "hot");
  CHECK(std::abs(r.value - 0.5) < 5.0 * r.error);  // t-like tails, see the first test
  CHECK(std::abs(r.value - 1.0) > 3.0 * r.error);
  CHECK_FALSE(compare(res.component("small").temperature.as_estimate(),
                      res.component("hot").temperature.as_estimate(), 3.0)
                  .agree);
}

TEST_CASE("two independent analyses (two forces) agree; the twin-run response is exact") {
  synth o1, o2;
  o2.f = 1.0;
  const auto a = fdt_analyzer{}.analyze(synthesize({small}, o1, 5));
  const auto b = fdt_analyzer{}.analyze(synthesize({small}, o2, 6));
  const auto cmp = compare_temperatures(a.component("small"), b.component("small"), 5.0);
  // Both estimate T = 1: consistency bands of 5 sigma (t-like tails, see the first test).
  CHECK(cmp.difference.agree);
  CHECK(std::abs(cmp.ratio.value - 1.0) < 5.0 * cmp.ratio.error);

  synth twin;
  twin.twin = true;
  const auto t = fdt_analyzer{}.analyze(synthesize({small}, twin, 7));
  const auto& c = t.component("small");
  for (std::size_t k = 0; k < t.lag.size(); ++k) CHECK(c.chi_mean[k] == doctest::Approx(small.mu * t.lag[k]));
  CHECK(std::abs(c.temperature.value - 1.0) < 5.0 * c.temperature.error);
}

TEST_CASE("short-time temperature: three-point fit of the transient, above T_eff") {
  // Twin run: chi = mu k dt exactly, so the least-squares slope over lags 1..3 is
  // (B_3 - B_1) / (chi_3 - chi_1) = [4 mu T dt + 2 s2 (e^{-dt/tau} - e^{-3 dt/tau})] / (2 mu dt).
  // A strong rattling variance s2 = 2 gives T_short = 2.9 against T_eff = 1 with a combined error
  // ~0.2, so the "> 3 sigma above" contrast holds with a wide margin (with s2 = 0.5 it would
  // miss ~5 % of seeds).
  const species_model rattler{"rattler", 1.0, 1.0, 2.0, 0.3};
  synth o;
  o.twin = true;
  const auto res = fdt_analyzer{}.analyze(synthesize({rattler}, o, 8));
  const auto& c = res.component("rattler");
  const double dt = o.dt, s2 = rattler.s2, tau = rattler.tau;
  const double slope = (4.0 * dt + 2.0 * s2 * (std::exp(-dt / tau) - std::exp(-3.0 * dt / tau))) / (2.0 * dt);
  CHECK(c.short_first == 1);
  CHECK(c.short_last == 3);
  CHECK(std::abs(c.short_time_temperature.value - slope / 2.0) < 5.0 * c.short_time_temperature.error);
  CHECK(c.short_time_temperature.value - c.temperature.value >
        3.0 * std::hypot(c.short_time_temperature.error, c.temperature.error));
}

namespace {
// Noise-free data: every realisation equal, so the jackknife errors vanish and the window rule
// reduces to its tolerance test. B = 2 T t + A (1 - exp(-t / tau)), chi = t (mu = 1).
fdt_data deterministic(double A, double tau, double dt = 0.1, int K = 101) {
  fdt_data d;
  fdt_component_data c{"g", Eigen::MatrixXd(3, K), Eigen::MatrixXd(3, K)};
  for (int k = 0; k < K; ++k) {
    const double t = k * dt;
    d.lag.push_back(t);
    c.correlation.col(k).setConstant(2.0 * t + A * (1.0 - std::exp(-t / tau)));
    c.response.col(k).setConstant(t);
  }
  d.components.push_back(std::move(c));
  return d;
}
}  // namespace

TEST_CASE("automatic window: a transient longer than min_fraction * t_max moves t_start later") {
  // Local slope 2 + (A / tau) e^{-t/tau}, reference (last quarter, t in [7.5, 10]) 2 (1 + 0.0063)
  // for A = 3, tau = 1.5. Settled when (A / tau) e^{-t/tau} - 0.0126 <= 0.05 * 2.0126, i.e.
  // t >= 1.5 ln(2 / 0.1132) = 4.31; lags are 0.1 apart and the 11-lag local fit (convex curve)
  // reads slightly high, so t_settle is expected in [4.2, 4.6].
  fdt_options o;
  o.window.min_fraction = 0.1;
  const auto res = fdt_analyzer{o}.analyze(deterministic(3.0, 1.5));
  const auto& c = res.component("g");
  CHECK(c.automatic_window.settled);
  CHECK(c.automatic_window.t_settle >= 4.2);
  CHECK(c.automatic_window.t_settle <= 4.6);
  CHECK(c.automatic_window.t_min == doctest::Approx(c.automatic_window.t_settle));
  CHECK(c.automatic_window.t_max == doctest::Approx(10.0));
  CHECK(c.automatic_temperature.error == doctest::Approx(0.0));
  // The residual transient in [4.3, 10] is (A / tau) e^{-t/tau} <= 0.11, i.e. at most a few % of
  // 2 T at the window start and much less on average.
  CHECK(c.automatic_temperature.value == doctest::Approx(1.0).epsilon(0.02));
  // The fixed window [1, 10] (min_fraction 0.1) holds the transient: its estimate is off, and
  // the two windows are flagged inconsistent (noise-free data, zero errors).
  CHECK(c.window.t_min == doctest::Approx(1.0));
  CHECK(c.temperature.value > 1.02);
  CHECK_FALSE(c.window_consistent);
  // With the window forced into the transient, the estimate is clearly off.
  fdt_options early = o;
  early.window.t_min = 0.5;
  const auto bad = fdt_analyzer{early}.analyze(deterministic(3.0, 1.5)).component("g");
  CHECK_FALSE(bad.window.automatic);
  CHECK(bad.temperature.value > 1.05);

  // With default options the min_fraction = 1/2 floor wins.
  const auto def = fdt_analyzer{}.analyze(deterministic(3.0, 1.5)).component("g");
  CHECK(def.window.t_min == doctest::Approx(5.0));
}

TEST_CASE("automatic window: a transient into the reference window is flagged unsettled") {
  // A = 30, tau = 5: local slope at t = 7.5 is 2 + 6 e^{-1.5} = 3.34 while the reference slope
  // over [7.5, 10] is about 3.05, further apart than 5 %: settled = false, window = reference.
  const auto c = fdt_analyzer{}.analyze(deterministic(30.0, 5.0)).component("g");
  CHECK_FALSE(c.automatic_window.settled);
  CHECK_FALSE(c.window.settled);  // the headline window carries the flag
  CHECK(c.automatic_window.t_min == doctest::Approx(7.5));
  CHECK(c.automatic_window.t_max == doctest::Approx(10.0));
  CHECK(c.window.t_min == doctest::Approx(5.0));
}

TEST_CASE("explicit window bounds and einstein_factor are honoured") {
  fdt_options o;
  o.window.t_min = 2.05;  // first lag >= 2.05 is 2.1
  o.window.t_max = 6.0;
  o.einstein_factor = 1.0;
  const auto c = fdt_analyzer{o}.analyze(deterministic(0.0, 1.0)).component("g");
  CHECK(c.window.first == 21);
  CHECK(c.window.last == 60);
  CHECK(c.window.t_min == doctest::Approx(2.1));
  CHECK(c.window.t_max == doctest::Approx(6.0));
  CHECK(c.temperature.value == doctest::Approx(2.0));  // slope 2, factor 1
  CHECK(c.long_time_fit.intercept == doctest::Approx(0.0).scale(1.0));
  // Local slopes: NaN where the centred block does not fit, 2 elsewhere.
  CHECK(std::isnan(c.local_slope.front()));
  CHECK(std::isnan(c.local_slope.back()));
  CHECK(c.local_slope[50] == doctest::Approx(2.0));
}

TEST_CASE("from_series, to_series and the summary table") {
  synth o;
  o.R = 4;
  o.K = 11;
  o.N = 10;
  const auto data = synthesize({small, large}, o, 3);
  // One series per realisation, columns = components, time = absolute time from an origin.
  std::vector<series> msd, resp;
  std::vector<double> origins;
  for (int r = 0; r < o.R; ++r) {
    series m, x;
    m.name = "msd";
    x.name = "response";
    m.columns = x.columns = {"small", "large"};
    const double origin = 100.0 * (r + 1);
    origins.push_back(origin);
    for (int k = 0; k < o.K; ++k) {
      m.append(k, origin + data.lag[static_cast<std::size_t>(k)],
               Eigen::RowVector2d(data.components[0].correlation(r, k), data.components[1].correlation(r, k)));
      x.append(k, origin + data.lag[static_cast<std::size_t>(k)],
               Eigen::RowVector2d(data.components[0].response(r, k), data.components[1].response(r, k)));
    }
    msd.push_back(m);
    resp.push_back(x);
  }
  const auto back = fdt_data::from_series(msd, resp, origins);
  REQUIRE(back.components.size() == 2);
  for (std::size_t k = 0; k < data.lag.size(); ++k) CHECK(back.lag[k] == doctest::Approx(data.lag[k]));
  CHECK(back.components[1].correlation.isApprox(data.components[1].correlation));
  CHECK(back.components[0].response.isApprox(data.components[0].response));
  CHECK_THROWS_AS((void)fdt_data::from_series(msd, resp), std::invalid_argument);  // lags differ without origins

  const auto res = fdt_analyzer{}.analyze(back);
  const auto s = res.to_series();
  REQUIRE(s.size() == 5);
  CHECK(s[0].name == "fdt_curve_small");
  CHECK(s[0].samples() == o.K);
  CHECK(s[0].values.cols() == static_cast<Eigen::Index>(s[0].columns.size()));
  CHECK(s[0].values(5, 2) == doctest::Approx(res.components[0].msd_mean[5]));
  CHECK(s[1].name == "fdt_temperature_small");
  CHECK(s[1].values(0, 0) == res.components[0].temperature.value);
  CHECK(s[3].name == "fdt_temperature_large");
  CHECK(s[4].name == "fdt_jackknife");
  CHECK(s[4].samples() == o.R);
  CHECK(s[4].values(2, 2) == res.components[1].temperature.samples[2]);
  const auto table = res.summary_table();
  MESSAGE(table);
  CHECK(table.find("small") != std::string::npos);
  CHECK(table.find("T_small / T_large") != std::string::npos);
}

TEST_CASE("bad input is rejected with a named field") {
  auto d = deterministic(0.0, 1.0);
  const fdt_analyzer an;
  auto one = d;
  one.components[0].correlation.conservativeResize(1, Eigen::NoChange);
  one.components[0].response.conservativeResize(1, Eigen::NoChange);
  CHECK_THROWS_AS((void)an.analyze(one), std::invalid_argument);  // R = 1
  auto shape = d;
  shape.components[0].response.conservativeResize(2, Eigen::NoChange);
  CHECK_THROWS_AS((void)an.analyze(shape), std::invalid_argument);
  auto order = d;
  order.lag[5] = order.lag[4];
  CHECK_THROWS_AS((void)an.analyze(order), std::invalid_argument);
  auto dup = d;
  dup.components.push_back(dup.components[0]);
  CHECK_THROWS_AS((void)an.analyze(dup), std::invalid_argument);
  auto nan_data = d;
  nan_data.components[0].correlation(1, 3) = NAN;
  CHECK_THROWS_AS((void)an.analyze(nan_data), std::invalid_argument);
  CHECK_THROWS_AS((void)an.analyze(d).component("nope"), std::invalid_argument);

  fdt_options o;
  o.einstein_factor = 0.0;
  CHECK_THROWS_AS(fdt_analyzer{o}, std::invalid_argument);
  o = {};
  o.window.min_fraction = 1.0;
  CHECK_THROWS_AS(fdt_analyzer{o}, std::invalid_argument);
  o = {};
  o.window.t_min = 5.0;
  o.window.t_max = 4.0;
  CHECK_THROWS_AS(fdt_analyzer{o}, std::invalid_argument);
  o = {};
  o.window.t_min = 9.95;  // only lag 10 left
  CHECK_THROWS_AS((void)fdt_analyzer{o}.analyze(d), std::invalid_argument);
  try {
    o.window.t_min = std::nullopt;
    o.short_time_lags = 1;
    (void)fdt_analyzer{o};
    FAIL("expected std::invalid_argument");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("short_time_lags") != std::string::npos);
  }
}

TEST_CASE("groups: the jackknife over groups of realisations (independent trajectories)") {
  // 20 realisations as 5 groups of 4: the headline error deletes one group (>= 4 groups); both
  // errors are reported; the estimate itself does not depend on the grouping. With every
  // realisation its own group the group jackknife is the realisation jackknife.
  auto data = synthesize({small}, synth{}, 21);
  const auto plain = fdt_analyzer{}.analyze(data);
  for (std::size_t r = 0; r < 20; ++r) data.group.push_back(r / 4);
  const auto grouped = fdt_analyzer{}.analyze(data);
  CHECK(grouped.groups == 5);
  CHECK(grouped.error_over_groups);
  const auto& c = grouped.component("small");
  CHECK(c.temperature.value == plain.component("small").temperature.value);
  CHECK(c.temperature.samples.size() == 5);
  CHECK(c.temperature.error == c.error_by_group);
  CHECK(c.error_by_realisation == doctest::Approx(plain.component("small").temperature.error));
  // Independent realisations: the two errors estimate the same thing (5 groups: within a factor 3).
  CHECK(c.error_by_group / c.error_by_realisation > 1.0 / 3.0);
  CHECK(c.error_by_group / c.error_by_realisation < 3.0);
  for (std::size_t r = 0; r < 20; ++r) data.group[r] = r;
  const auto own = fdt_analyzer{}.analyze(data).component("small");
  CHECK(own.error_by_group == doctest::Approx(own.error_by_realisation));
  // A group with no realisation is refused naming the field.
  data.group.assign(20, 0);
  data.group[0] = 2;
  CHECK_THROWS_WITH_AS(fdt_analyzer{}.analyze(data), doctest::Contains("group 1 has no realisation"),
                       std::invalid_argument);
}
