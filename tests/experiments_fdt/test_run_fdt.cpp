// edwards::run_fdt end to end on a small sheared packing with few origins: the output file holds
// every series the analysis used and its results (re-analysing the stored per-origin series gives
// the stored T_dyn), the parameters are recorded, and bad options are refused naming the field
// before any file is written. Statistics are not tested here (3 origins): see test_fdt_calibration.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <variant>

#include <fmt/core.h>

#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/packing.hpp"
#include "packing_support.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

using edwards::testing::scratch_dir;

using edwards::testing::small_packing;

// Few origins, short windows: ~4000 steps of 32 grains.
fdt_parameters small_run(const std::string& output) {
  fdt_parameters p;
  p.transient_strain = 0.005;
  p.origins = 3;
  p.window_strain = 0.01;
  p.lags = 8;
  p.forces = {1.7e-5, 2.6e-5};
  p.twin = true;
  p.seed = 11;
  p.output = output;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  return p;
}

double number(const io::parameter_value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw std::logic_error("not a number");
}

double param(const io::run_metadata& m, const std::string& name) {
  const auto* v = m.find(name);
  REQUIRE_MESSAGE(v != nullptr, "parameter " << name << " not recorded");
  return number(*v);
}

double attribute(const std::string& path, const std::string& object, const std::string& name) {
  return number(io::read_attribute(path, object, name));
}

}  // namespace

TEST_CASE("run_fdt writes every series, the fits, T_dyn attributes and its parameters") {
  scratch_dir dir;
  const auto path = dir.file("fdt.h5");
  const auto p = small_run(path);
  const auto summary = run_fdt(small_packing(), p, io::run_metadata{});
  REQUIRE_FALSE(summary.interrupted);
  REQUIRE(summary.species == std::vector<std::string>{"large", "small"});
  REQUIRE(summary.per_force.size() == 2);

  // Parameters, and the step count they imply: transient + origins x window x (forces + 1).
  const auto meta = io::read_snapshot(path).meta;
  CHECK(meta.subcommand == "fdt");
  CHECK(meta.seed == 11);
  CHECK(param(meta, "origins") == 3);
  CHECK(param(meta, "lags") == 8);
  CHECK(param(meta, "twin") == 1);
  CHECK(param(meta, "einstein_factor") == 2.0);
  CHECK(param(meta, "shear_rate") == p.shear_rate);
  CHECK(param(meta, "force_0") == 1.7e-5);
  CHECK(param(meta, "force_1") == 2.6e-5);
  CHECK(param(meta, "friction") == 0.0);
  CHECK(param(meta, "dt") == summary.dt);
  const double window = param(meta, "window_steps");
  CHECK(window == param(meta, "sample_interval") * 8);
  CHECK(static_cast<double>(summary.steps_total) == param(meta, "transient_steps") + 3 * window * 3);

  // Every series: background, raw per force (means and every origin), twins, analysis output.
  std::set<std::string> names;
  for (const auto& s : io::read_series(path)) names.insert(s.name);
  std::vector<std::string> expected = {"energy", "kinetic_temperature_x", "kinetic_temperature_3d", "pressure_tensor",
                                       "twin_msd"};
  for (int j = 0; j < 2; ++j) {
    for (const auto* base : {"msd", "response", "unperturbed_response"}) {
      expected.push_back(fmt::format("f{}_{}", j, base));
      for (int k = 0; k < 3; ++k) expected.push_back(fmt::format("f{}_{}_origin_{}", j, base, k));
    }
    expected.push_back(fmt::format("f{}_fdt_jackknife", j));
    for (const auto* sp : {"large", "small"}) {
      expected.push_back(fmt::format("f{}_fdt_curve_{}", j, sp));
      expected.push_back(fmt::format("f{}_fdt_temperature_{}", j, sp));
    }
  }
  for (int k = 0; k < 3; ++k) expected.push_back(fmt::format("twin_msd_origin_{}", k));
  for (const auto& n : expected) CHECK_MESSAGE(names.count(n) == 1, "series " << n << " missing");

  const auto curve = io::read_series(path, "f0_fdt_curve_large");
  CHECK(curve.columns ==
        std::vector<std::string>{"chi", "chi_error", "msd", "msd_error", "local_slope", "local_slope_error"});
  CHECK(curve.samples() == 8);
  const auto fit = io::read_series(path, "f0_fdt_temperature_large");
  CHECK(fit.columns.front() == "T_eff");
  CHECK(fit.samples() == 1);

  for (std::size_t j = 0; j < 2; ++j) {
    const auto group = fmt::format("/results/f{}", j);
    CHECK(attribute(path, group, "force") == p.forces[j]);
    for (const auto& comp : summary.per_force[j].fdt.components) {
      CHECK(attribute(path, group + "/" + comp.name, "T_dyn") == comp.temperature.value);
      CHECK(attribute(path, group + "/" + comp.name, "T_dyn_error") == comp.temperature.error);
      const auto stored = io::read_series(path, fmt::format("f{}_fdt_temperature_{}", j, comp.name));
      CHECK(stored.values(0, 0) == comp.temperature.value);
    }
    CHECK(std::isfinite(attribute(path, group, "species_ratio")));
  }
  CHECK(std::isfinite(attribute(path, "/results/force_ratio_f0_f1/large", "ratio")));
  CHECK(attribute(path, "/results", "completed_origins") == 3);
  CHECK(attribute(path, "/results", "interrupted") == 0);
  CHECK(attribute(path, "/results/kinetic/small", "T_kin_x") == summary.kinetic_temperature_x[1]);

  // The stored per-origin series are the analysis input: twins take B from the unperturbed run
  // and chi = perturbed - unperturbed. Re-analysing them gives the stored temperatures.
  for (std::size_t j = 0; j < 2; ++j) {
    std::vector<series> b, chi;
    for (int k = 0; k < 3; ++k) {
      b.push_back(io::read_series(path, fmt::format("twin_msd_origin_{}", k)));
      auto r = io::read_series(path, fmt::format("f{}_response_origin_{}", j, k));
      r.values -= io::read_series(path, fmt::format("f{}_unperturbed_response_origin_{}", j, k)).values;
      chi.push_back(std::move(r));
    }
    const auto again = fdt_analyzer(p.analysis).analyze(fdt_data::from_series(b, chi));
    for (const auto& comp : summary.per_force[j].fdt.components)
      CHECK(again.component(comp.name).temperature.value ==
            doctest::Approx(comp.temperature.value).epsilon(1e-12));
  }
}

TEST_CASE("run_fdt refuses bad options naming the field and the accepted range, before writing anything") {
  scratch_dir dir;
  const auto path = dir.file("refused.h5");
  struct bad {
    const char* field;
    std::function<void(fdt_parameters&)> edit;
  };
  const std::vector<bad> cases = {
      {"shear_rate", [](fdt_parameters& p) { p.shear_rate = 0.0; }},
      {"dt", [](fdt_parameters& p) { p.dt = -1.0; }},
      {"transient_strain", [](fdt_parameters& p) { p.transient_strain = -0.1; }},
      {"origins", [](fdt_parameters& p) { p.origins = 1; }},
      {"window_strain", [](fdt_parameters& p) { p.window_strain = 0.0; }},
      {"lags", [](fdt_parameters& p) { p.lags = 4; }},
      {"forces", [](fdt_parameters& p) { p.forces = {}; }},
      {"forces", [](fdt_parameters& p) { p.forces = {1e-5, -1e-5}; }},
      {"einstein_factor", [](fdt_parameters& p) { p.analysis.einstein_factor = 0.0; }},
      {"friction", [](fdt_parameters& p) { p.contact.friction = -0.3; }},
      {"axes: y", [](fdt_parameters& p) { p.axes = {1}; }},
      {"axes: zx", [](fdt_parameters& p) { p.axes = {2, 0}; }},
      {"axes: xx", [](fdt_parameters& p) { p.axes = {0, 0}; }},
      {"axes: none;", [](fdt_parameters& p) { p.axes = {}; }},
  };
  for (const auto& c : cases) {
    auto p = small_run(path);
    c.edit(p);
    std::string what;
    try {
      (void)run_fdt(small_packing(), p, io::run_metadata{});
    } catch (const std::invalid_argument& e) {
      what = e.what();
    }
    CHECK_MESSAGE(what.find(c.field) != std::string::npos, "field " << c.field << ": message '" << what << "'");
    CHECK_MESSAGE(what.find("accepted") != std::string::npos, "no accepted range in '" << what << "'");
    CHECK_FALSE(std::filesystem::exists(path));
  }
}
