// Calibration of the Einstein-relation ("dynamic") temperature, PHYSICS.md section 5: the analysis
// of the sheared experiment, applied to an equilibrium Langevin liquid of the same grains at a
// known temperature T, must return T for both species. In equilibrium the fluctuation-dissipation
// theorem gives B_s(t) = 2 T chi_s(t) at every lag t in one dimension (D = T mu, chi = mu t,
// B = 2 D t at long times; B = T t^2 / m, chi = t^2 / (2 m) ballistically), so this settles the
// factor 2 (fdt_options::einstein_factor) and checks the whole chain: balanced signs, the
// perturbation_force term inside the integrator, twin-run subtraction, msd / response over
// many origins, window, jackknife.
//
// The state (calibration_run.hpp). Binary Hertz spheres (radii 1 and 0.714, 50/50, 128 grains),
// frictionless and without contact damping, so that the bath alone fixes T. Volume fraction 0.50:
// a dense liquid, below the glass transition of the mixture, where grains diffuse. T = 1e-2
// (G R^3; T / (k_n R^(5/2)) ~ 0.006; mean overlap of a contact 0.12 R, 2.7 contacts per grain): hot enough that over one 200-step
// window (t = 20; dt = 0.1 ~ t_c / 40 for a thermal collision of two small grains) the motion has
// gone through the ballistic regime into diffusion (B grows linearly in t from t ~ 5 on; at t = 20
// rms displacements are 0.38 R for the large and 0.59 R for the small grains). The relation
// being tested does not depend on T; a granular T ~ 1e-5 would need ~15x more steps.
// gamma = 0.3 (1/gamma = 3.3, well inside the window): collisions, not only the bath, set the
// motion (B(20) is half that of free grains in the same bath); a smaller gamma makes the twins
// decorrelate faster (chaos), a larger one makes the dynamics bath-dominated.
//
// Twin runs: at each origin the unperturbed run is copied and the copy is forced with
// f eps_i along x (f R / T = 0.01); with noise keyed by (step, grain id) the twins see the same
// noise, so chi = <eps_i (x_pert - x_unpert)> / f has almost no noise at short lags (the direct
// estimator <eps_i (x_i - x_i(t_w))> / f has a noise sqrt(B / N_s) / f per origin, ~60 times the
// signal at t = 20; f would have to be ~60 times larger, far from linear response). Its
// error grows with the lag as the twins decorrelate; at t = 20 it is comparable to the
// intrinsic error of B (sqrt(2 / N_s) per origin), which sets the window length.
//
// Window: the automatic rule with min_fraction = 0.1 instead of 1/2. In equilibrium there is no
// transient to exclude (the theorem holds at every lag), and the longer lever arm halves the
// variance of the slope; the settle test of the rule still runs. The default min_fraction is
// checked too, against its own (larger) error.
//
// Tolerance: 3 % per species, as issue 3 asks. Measured with this setup (1500 origins, seed 1):
// T / T0 = 1.012 +- 0.007 (large), 1.007 +- 0.007 (small), jackknife errors; so 3 % is more than
// 4 sigma, and the test asserts sigma < 0.75 % so that the tolerance stays statistically
// meaningful if the numbers change. Time-step bias, 1500 origins each, seeds 1 and 2:
//   dt = 0.2:  1.001, 1.004 (large)   0.991, 1.006 (small)
//   dt = 0.1:  1.012, 1.020           1.007, 1.000
//   dt = 0.05: 1.003, 1.007           0.992, 0.990        (each +- 0.007; seed 1: 1200 origins)
// no trend with dt; pooled over the six runs 1.008 +- 0.003 (large), 0.998 +- 0.003 (small).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/core.h>

#include "calibration_run.hpp"

using namespace edwards;

namespace {

const testing::calibration_outcome& calibration() {
  static const testing::calibration_outcome out = testing::run_calibration(testing::calibration_setup{});
  return out;
}

fdt_options calibration_options(double einstein_factor = 2.0) {
  fdt_options o;
  o.einstein_factor = einstein_factor;
  o.window.min_fraction = 0.1;
  return o;
}

}  // namespace

TEST_CASE("The FDT analysis of an equilibrium Langevin liquid recovers the bath temperature (both species)") {
  const testing::calibration_setup setup;
  const double t0 = setup.temperature;
  const auto& run = calibration();
  MESSAGE(fmt::format("{} steps in {:.1f} s wall, {:.1f} s cpu", run.steps, run.seconds, run.cpu_seconds));
  REQUIRE(run.data.components.size() == 2);

  const auto result = fdt_analyzer(calibration_options()).analyze(run.data);
  REQUIRE(result.realisations == static_cast<int>(setup.origins));
  for (const auto& c : result.components) {
    const double ratio = c.temperature.value / t0, error = c.temperature.error / t0;
    MESSAGE(fmt::format("{}: T_eff / T = {:.4f} +- {:.4f} on [{:g}, {:g}] (settled {}); T_short / T = {:.4f} +- {:.4f}",
                        c.name, ratio, error, c.window.t_min, c.window.t_max, c.window.settled,
                        c.short_time_temperature.value / t0, c.short_time_temperature.error / t0));
    CHECK(c.window.settled);
    CHECK(std::abs(ratio - 1.0) < 0.03);
    CHECK(error < 0.0075);  // 3 % > 4 sigma: the tolerance is not swamped by noise
    // The theorem holds at short lags too (ballistic regime), with its own error.
    CHECK(std::abs(c.short_time_temperature.value / t0 - 1.0) < 0.03);
    CHECK(c.short_time_temperature.error / t0 < 0.0075);
  }
  // One temperature for both species (the paper's claim, trivially true here).
  const auto r = result.temperature_ratio(result.components[0].name, result.components[1].name);
  MESSAGE(fmt::format("T_large / T_small = {:.4f} +- {:.4f}", r.value, r.error));
  CHECK(std::abs(r.value - 1.0) < 4.0 * r.error);
}

TEST_CASE("Forced along x and z at once (fdt --axes xz), each axis alone recovers the bath temperature") {
  // The two-axis measurement: in linear response the axes do not mix (independent signs average
  // the cross terms away), so each axis obeys B = 2 T chi by itself, and their mean curves too.
  testing::calibration_setup setup;
  setup.both_axes = true;
  const double t0 = setup.temperature;
  auto run = testing::run_calibration(setup);
  REQUIRE(run.data.components.size() == 4);
  // The headline of fdt --axes xz: per species the mean of the two axes' B and chi.
  for (std::size_t s = 0; s < 2; ++s) {
    const auto& x = run.data.components[s];
    const auto& z = run.data.components[s + 2];
    run.data.components.push_back({x.name.substr(0, x.name.size() - 2), (x.correlation + z.correlation) / 2.0,
                                   (x.response + z.response) / 2.0});
  }
  const auto result = fdt_analyzer(calibration_options()).analyze(run.data);
  for (const auto& c : result.components) {
    const double ratio = c.temperature.value / t0, error = c.temperature.error / t0;
    MESSAGE(fmt::format("{}: T_eff / T = {:.4f} +- {:.4f}", c.name, ratio, error));
    CHECK(std::abs(ratio - 1.0) < 0.03);
    // 3 % > 3.5 sigma along one axis. The error bar scatters itself: 0.0076-0.0080 along one axis
    // with the thermostat's ziggurat normals, 0.0070-0.0078 with Box-Muller's before.
    CHECK(error < 0.0085);
  }
  // The two axes' mean is the better estimate: its error is below either axis' alone.
  for (std::size_t s = 0; s < 2; ++s)
    CHECK(result.components[4 + s].temperature.error <
          0.9 * std::min(result.components[s].temperature.error, result.components[s + 2].temperature.error));
  for (const char* sp : {"large", "small"}) {
    const auto r = result.temperature_ratio(std::string(sp) + "_z", std::string(sp) + "_x");
    MESSAGE(fmt::format("{}: T_z / T_x = {:.4f} +- {:.4f}", sp, r.value, r.error));
    CHECK(std::abs(r.value - 1.0) < 4.0 * r.error);
  }
}

TEST_CASE("Without the factor 2 of the 1-D Einstein relation the calibration fails") {
  // The contract: B = 2 T chi. With einstein_factor = 1 the analyzer reports slope = 2 T, a
  // 100 % error, far outside the 3 % tolerance and its statistical error.
  const double t0 = testing::calibration_setup{}.temperature;
  const auto result = fdt_analyzer(calibration_options(1.0)).analyze(calibration().data);
  for (const auto& c : result.components) {
    MESSAGE(fmt::format("{}: einstein_factor 1 gives T / T0 = {:.3f}", c.name, c.temperature.value / t0));
    CHECK(std::abs(c.temperature.value / t0 - 1.0) > 0.03 + 4.0 * c.temperature.error / t0);
    CHECK(c.temperature.value / t0 == doctest::Approx(2.0).epsilon(0.03));
  }
}

TEST_CASE("The default window (last half of the lags) agrees within its own error") {
  // min_fraction = 1/2 fits [t_max / 2, t_max] only: about 1.5 times the error of the longer
  // window, so the check is at 4 of its own sigmas rather than at 3 %.
  const double t0 = testing::calibration_setup{}.temperature;
  const auto result = fdt_analyzer(fdt_options{}).analyze(calibration().data);
  for (const auto& c : result.components) {
    MESSAGE(fmt::format("{}: default window [{:g}, {:g}]: T / T0 = {:.4f} +- {:.4f}", c.name, c.window.t_min,
                        c.window.t_max, c.temperature.value / t0, c.temperature.error / t0));
    CHECK(std::abs(c.temperature.value / t0 - 1.0) < 4.0 * c.temperature.error / t0);
  }
}

TEST_CASE("The bath holds the kinetic temperature of both species at T") {
  // m <v_x^2> per species over the unperturbed run: ~2e6 grain samples with a velocity
  // correlation time ~1/gamma ~ 3 samples, statistical error ~0.15 %; BAOAB's O(dt^2) bias of the
  // velocity marginal was measured below 0.4 % (0.997, 0.999 at dt = 0.1; 0.999, 0.998 at 0.05).
  const double t0 = testing::calibration_setup{}.temperature;
  for (const double tk : calibration().kinetic_temperature) {
    MESSAGE(fmt::format("T_kin / T = {:.4f}", tk / t0));
    CHECK(tk / t0 == doctest::Approx(1.0).epsilon(0.01));
  }
}
