// The error bars of T_dyn can be trusted: over K independent sheared trajectories (each its own
// kick, transient and signs), the scatter of the per-trajectory T_dyn matches their own
// jackknife errors (over that trajectory's origins) within a factor 1.5, for both species.
// The scaled-down run (200 grains, K = 8, 12 origins each, shear rate 1e-3 so a strain is
// 10x fewer steps, f = 1.5e-3 so that each trajectory alone resolves T_dyn to ~15 % and the
// slope's ratio estimator is in its near-Gaussian regime) is in the normal suite (~0.45 M
// steps, ~14 s of cpu); the validation build (EDWARDS_FDT_ERRORS_VALIDATION, ctest -L
// validation) runs the reproduction's rate 1e-4, K = 16 trajectories of one packing and then
// 16 independent packings (~16 M steps, ~5 min of one core).
//
// What it found: with a transient of 0.3 strain the large grains' scatter was half their
// jackknife error (ratio 0.50; small grains 0.81): the trajectories, started from one packing,
// were still correlated through it (large grains rearrange least). With the transient at one
// strain unit (what fdt uses by default) the ratios are 0.94 and 0.85 at rate 1e-3.
//
// At rate 1e-4 (2026-12-23): 16 trajectories of one packing scatter by 2.31e-5 (large) and
// 2.30e-5 (small) against rms jackknife errors of 4.47e-5 and 2.59e-5 (ratios 0.52, 0.89);
// 16 independent packings (seeds 101-116) scatter by 3.28e-5 and 3.17e-5 against 4.19e-5 and
// 2.44e-5 (0.78, 1.30), their two species' T_dyn correlated 0.67, and with the pressure during
// shear (11.6 +- 2.1 MPa at the packings' fixed volumes) 0.34 and 0.60. So each packing carries an
// offset of T_dyn common to both species, which trajectories of that packing share: their
// scatter measures the error of that packing's T_dyn, not of the ensemble of packings (hence
// pool_fdt's jackknife over packings, fdt_pool.cpp). The species ratio hardly feels it: it
// scatters by 0.256 over the trajectories and 0.240 over the packings (jackknife 0.333 rms;
// ratio 0.72). The test over packings is the one the issue asks for (independent packings and
// seeds); the one over trajectories of one packing keeps only the bound that matters there:
// its jackknife is not smaller than its scatter (at rate 1e-4 the large grains' is twice it).
#include <doctest/doctest.h>

#include <cmath>

#include <fmt/core.h>

#include "edwards/core/parallel.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/packing.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

struct setup {
  int grains;
  double rate, transient, window, force;
  std::size_t origins, lags, trajectories;
};

#ifdef EDWARDS_FDT_ERRORS_VALIDATION
constexpr setup chosen{200, 1e-4, 1.0, 0.3, 3e-4, 12, 40, 16};
#else
constexpr setup chosen{200, 1e-3, 1.0, 0.3, 1.5e-3, 12, 20, 8};
#endif

io::loaded_packing packing_of(std::uint64_t seed) {
  packing_parameters pp;
  pp.grains = chosen.grains;
  pp.seed = seed;
  const auto pk = prepare_packing(pp);
  io::loaded_packing start;
  start.state = pk.state;
  start.box = pk.box;
  return start;
}

fdt_parameters protocol(const std::string& output, std::uint64_t seed, std::size_t trajectories) {
  fdt_parameters p;
  p.shear_rate = chosen.rate;
  p.transient_strain = chosen.transient;
  p.window_strain = chosen.window;
  p.origins = chosen.origins;
  p.lags = chosen.lags;
  p.forces = {chosen.force};
  p.twin = true;
  p.seed = seed;
  p.trajectories = trajectories;
  p.output = output;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  return p;
}

// The species ratio's scatter over independent estimates against their own jackknife errors.
double ratio_test(const std::vector<fdt_result>& alone) {
  double sum = 0.0, sum2 = 0.0, err2 = 0.0;
  const double n = static_cast<double>(alone.size());
  for (const auto& r : alone) {
    const auto q = r.temperature_ratio(r.components[0].name, r.components[1].name);
    sum += q.value;
    sum2 += q.value * q.value;
    err2 += q.error * q.error;
  }
  const double scatter = std::sqrt((sum2 - sum * sum / n) / (n - 1.0));
  const double rms = std::sqrt(err2 / n);
  MESSAGE("species ratio: mean " << sum / n << ", scatter " << scatter << ", rms jackknife error " << rms
                                 << ", ratio " << scatter / rms);
  return scatter / rms;
}

}  // namespace

TEST_CASE("fdt: the scatter of T_dyn over trajectories of one packing against the jackknife error") {
  edwards::testing::scratch_dir dir;
  const auto sum = run_fdt(packing_of(3), protocol(dir.file("errors.h5"), 7, chosen.trajectories), {});
  REQUIRE_FALSE(sum.interrupted);
  REQUIRE(sum.per_force.size() == 1);
  const auto& f = sum.per_force.front();
  REQUIRE(f.trajectories.size() == chosen.trajectories);
  for (std::size_t c = 0; c < f.fdt.components.size(); ++c) {
    const auto s = scatter_of(f.trajectories, c);
    const double ratio = s.scatter / s.rms_error;
    MESSAGE(f.fdt.components[c].name << ": mean T_dyn " << s.mean << ", scatter " << s.scatter << ", rms jackknife error "
                                     << s.rms_error << ", ratio " << ratio << "; pooled " << f.fdt.components[c].temperature.value
                                     << " +- " << f.fdt.components[c].temperature.error);
    // Resolved: the mean is several of its standard errors away from zero (else the test
    // would compare two noises of a ratio with a vanishing denominator).
    CHECK(s.mean > 3.0 * s.scatter / std::sqrt(static_cast<double>(s.count)));
#ifndef EDWARDS_FDT_ERRORS_VALIDATION
    CHECK(ratio >= 1.0 / 1.5);
#endif
    CHECK(ratio <= 1.5);
    // The pooled error over trajectories agrees with scatter / sqrt(K) (the same data, another
    // estimator of the same error), within the same factor.
    const double expected = s.scatter / std::sqrt(static_cast<double>(s.count));
    CHECK(f.fdt.components[c].error_by_group / expected >= 1.0 / 1.5);
    CHECK(f.fdt.components[c].error_by_group / expected <= 1.5);
  }
  const double r = ratio_test(f.trajectories);
  CHECK(r <= 1.5);
}

#ifdef EDWARDS_FDT_ERRORS_VALIDATION
TEST_CASE("fdt: the scatter of T_dyn over independent packings matches the jackknife error within 1.5") {
  edwards::testing::scratch_dir dir;
  std::vector<fdt_result> alone;
  fdt_pool_parameters pool;
  for (std::uint64_t k = 0; k < chosen.trajectories; ++k) {
    const auto p = protocol(dir.file(fmt::format("packing_{}.h5", k)), 7 + k, 1);
    const auto sum = run_fdt(packing_of(101 + k), p, {});
    REQUIRE_FALSE(sum.interrupted);
    alone.push_back(sum.per_force.front().fdt);
    pool.inputs.push_back(p.output);
  }
  pool.output = dir.file("pooled.h5");
  const auto pooled = pool_fdt(pool, {});
  const auto& pf = pooled.per_force.front();
  REQUIRE(pf.groups_are_runs());
  for (std::size_t c = 0; c < alone.front().components.size(); ++c) {
    const auto s = scatter_of(alone, c);
    const double ratio = s.scatter / s.rms_error;
    MESSAGE(alone.front().components[c].name << ": mean T_dyn " << s.mean << ", scatter " << s.scatter
                                             << ", rms jackknife error " << s.rms_error << ", ratio " << ratio);
    CHECK(s.mean > 3.0 * s.scatter / std::sqrt(static_cast<double>(s.count)));
    CHECK(ratio >= 1.0 / 1.5);
    CHECK(ratio <= 1.5);
    // The pool's jackknife over packings against scatter / sqrt(K).
    const double expected = s.scatter / std::sqrt(static_cast<double>(s.count));
    CHECK(pf.fdt.components[c].temperature.error / expected >= 1.0 / 1.5);
    CHECK(pf.fdt.components[c].temperature.error / expected <= 1.5);
  }
  const double r = ratio_test(alone);
  CHECK(r >= 1.0 / 1.5);
  CHECK(r <= 1.5);
}
#endif
