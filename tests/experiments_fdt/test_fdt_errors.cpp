// The error bars of T_dyn can be trusted: over K independent sheared trajectories (each its own
// kick, transient and signs), the scatter of the per-trajectory T_dyn matches their own
// jackknife errors (over that trajectory's origins) within a factor 1.5, for both species.
// The scaled-down run (200 grains, K = 8, 12 origins each, shear rate 1e-3 so a strain is
// 10x fewer steps, f = 1.5e-3 so that each trajectory alone resolves T_dyn to ~15 % and the
// slope's ratio estimator is in its near-Gaussian regime) is in the normal suite (~0.45 M
// steps, ~14 s of cpu); the validation build (EDWARDS_FDT_ERRORS_VALIDATION, ctest -L
// validation) runs the reproduction's rate 1e-4 with K = 16.
//
// What it found: with a transient of 0.3 strain the large grains' scatter was half their
// jackknife error (ratio 0.50; small grains 0.81): the trajectories, started from one packing,
// were still correlated through it (large grains rearrange least). With the transient at one
// strain unit (what fdt uses by default) the ratios are 0.94 and 0.85. So decorrelation of the
// trajectories needs about one strain of shear, and the test checks it.
#include <doctest/doctest.h>

#include <cmath>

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

}  // namespace

TEST_CASE("fdt: the scatter of T_dyn over independent trajectories matches the jackknife error within 1.5") {
  packing_parameters pp;
  pp.grains = chosen.grains;
  pp.seed = 3;
  const auto pk = prepare_packing(pp);
  io::loaded_packing start;
  start.state = pk.state;
  start.box = pk.box;

  edwards::testing::scratch_dir dir;
  fdt_parameters p;
  p.shear_rate = chosen.rate;
  p.transient_strain = chosen.transient;
  p.window_strain = chosen.window;
  p.origins = chosen.origins;
  p.lags = chosen.lags;
  p.forces = {chosen.force};
  p.twin = true;
  p.seed = 7;
  p.trajectories = chosen.trajectories;
  p.output = dir.file("errors.h5");
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  const auto sum = run_fdt(start, p, {});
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
    CHECK(ratio >= 1.0 / 1.5);
    CHECK(ratio <= 1.5);
    // The pooled error over trajectories agrees with scatter / sqrt(K) (the same data, another
    // estimator of the same error), within the same factor.
    const double expected = s.scatter / std::sqrt(static_cast<double>(s.count));
    CHECK(f.fdt.components[c].error_by_group / expected >= 1.0 / 1.5);
    CHECK(f.fdt.components[c].error_by_group / expected <= 1.5);
  }
}
