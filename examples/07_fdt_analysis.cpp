// Example 07: the fluctuation-dissipation analyzer on data with a known temperature.
//
// What it teaches
//  - The input of fdt_analyzer (edwards/analysis/fdt_analyzer.hpp): per component (species),
//    R realisations (time origins) of a correlation B_r(t_k) (mean-square displacement) and an
//    integrated response chi_r(t_k) on one grid of lags. It knows nothing of grains: any data
//    in that shape works, here synthetic free Brownian particles.
//  - The Einstein relation it tests: a free particle of mobility mu at temperature T has
//    B(t) = 2 mu T t and chi(t) = mu t, so B = 2 T chi: the slope of the parametric plot B(chi)
//    is 2 T, the analyzer's T_eff = slope / einstein_factor (2).
//  - Two estimators of chi, as in `edwards fdt`: the direct one, <eps_i x_i> / f, whose noise
//    <eps_i x_i^noise> / f shrinks only as 1 / (f sqrt(N)); and the twin one,
//    <eps_i (x_i^perturbed - x_i^unperturbed)> / f from two runs with the same noise, which
//    removes that noise (for free particles exactly; in a packing until chaos separates the twins).
//  - Error bars: a delete-one jackknife over realisations; ratios between species use the same
//    deletions, so their errors are right although the species share realisations.
//
// What it checks (exit code 1 if not): both estimators recover each species' T within 3 sigma;
// the twin estimate is within 3 % (its error is ~1 %: B from N = 1000 particles and 30
// realisations); the species ratio T_hot / T_cold = 3 within 3 sigma; the twin error bar is the
// smaller one.
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

#include "edwards/analysis/fdt_analyzer.hpp"
#include "edwards/core/rng.hpp"

using namespace edwards;

int main() {
  const int realisations = 30, lags = 51, particles = 1000;
  const double mobility = 1.0, dt = 1.0, force = 1e-4;
  struct species_spec {
    const char* name;
    double temperature;
  };
  const species_spec spec[] = {{"hot", 3e-5}, {"cold", 1e-5}};
  const counter_rng rng(2002);

  fdt_data direct, twin;
  for (int k = 0; k < lags; ++k) direct.lag.push_back(k * dt);
  twin.lag = direct.lag;
  for (std::size_t s = 0; s < 2; ++s) {
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(realisations, lags), chi = b, b_twin = b, chi_twin = b;
    for (int r = 0; r < realisations; ++r)
      for (int i = 0; i < particles; ++i) {
        const double eps = i % 2 == 0 ? 1.0 : -1.0;  // balanced signs: no net force
        const auto grain = static_cast<std::uint64_t>((s * realisations + static_cast<std::size_t>(r)) * particles +
                                                      static_cast<std::size_t>(i));
        double noise = 0.0;  // the unperturbed trajectory (the twin)
        for (int k = 1; k < lags; ++k) {
          noise += std::sqrt(2.0 * mobility * spec[s].temperature * dt) *
                   rng.normal4(static_cast<std::uint64_t>(k), grain, 7).z[0];
          const double x = noise + mobility * force * eps * k * dt;  // perturbed: plus the response to f eps_i
          b(r, k) += x * x / particles;                                // direct: B of the perturbed run
          chi(r, k) += eps * x / (force * particles);
          b_twin(r, k) += noise * noise / particles;                   // twin: B of the unperturbed run,
          chi_twin(r, k) += eps * (x - noise) / (force * particles);   // chi of the difference
        }
      }
    direct.components.push_back({spec[s].name, b, chi});
    twin.components.push_back({spec[s].name, b_twin, chi_twin});
  }

  const fdt_analyzer analyzer;  // automatic long-time window, einstein_factor 2
  const fdt_result rd = analyzer.analyze(direct), rt = analyzer.analyze(twin);
  fmt::print("direct response estimator:\n{}\ntwin-run estimator:\n{}\n", rd.summary_table(), rt.summary_table());

  int failures = 0;
  const auto check = [&](bool ok, const std::string& what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what.c_str());
      ++failures;
    }
  };
  for (std::size_t s = 0; s < 2; ++s) {
    const double t_true = spec[s].temperature;
    const auto& d = rd.component(spec[s].name).temperature;
    const auto& t = rt.component(spec[s].name).temperature;
    fmt::print("{:>5}: T = {:.2e}; direct {:.3e} +- {:.1e}; twin {:.4e} +- {:.1e}\n", spec[s].name, t_true, d.value,
               d.error, t.value, t.error);
    check(std::abs(d.value - t_true) < 3.0 * d.error, fmt::format("direct T of {} within 3 sigma", spec[s].name));
    check(std::abs(t.value - t_true) < 3.0 * t.error, fmt::format("twin T of {} within 3 sigma", spec[s].name));
    check(std::abs(t.value / t_true - 1.0) < 0.03, fmt::format("twin T of {} within 3 %", spec[s].name));
    check(t.error < d.error, fmt::format("twin runs give the smaller error bar for {}", spec[s].name));
  }
  const auto ratio = rt.temperature_ratio("hot", "cold");
  fmt::print("T_hot / T_cold = {:.3f} +- {:.3f} (exact 3)\n", ratio.value, ratio.error);
  check(std::abs(ratio.value - 3.0) < 3.0 * ratio.error, "species ratio within 3 sigma");
  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
