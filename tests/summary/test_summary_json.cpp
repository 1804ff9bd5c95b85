// summary.json (docs/reference/summary.md): every number a summary gives is the one its HDF5
// file holds (read back from the file, not compared with constants), the header records who made
// it and with what, the write is atomic, and the same seed gives the same summary.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <variant>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/shear.hpp"
#include "edwards/protocols/summary.hpp"
#include "packing_support.hpp"
#include "test_support.hpp"

using namespace edwards;
using json = nlohmann::json;
using edwards::testing::scratch_dir;

namespace {

json read_json(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "no file " << path);
  return json::parse(in);
}

double attribute(const std::string& path, const std::string& object, const std::string& name) {
  const auto v = io::read_attribute(path, object, name);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw std::logic_error(object + "@" + name + " is not a number");
}

// A JSON number equal to an HDF5 double; null where the file holds NaN.
void check_same(const json& j, double file_value, const std::string& what) {
  if (std::isnan(file_value)) {
    CHECK_MESSAGE(j.is_null(), what << ": file NaN, summary " << j.dump());
  } else {
    REQUIRE_MESSAGE(j.is_number(), what << ": summary " << j.dump());
    CHECK_MESSAGE(j.get<double>() == file_value, what << ": summary " << j.get<double>() << ", file " << file_value);
  }
}

// The header every summary carries, against the file's own metadata.
void check_header(const json& s, const std::string& h5, const std::string& subcommand) {
  const auto meta = io::read_snapshot(h5).meta;
  CHECK(s["schema"] == "edwards.summary/1");
  CHECK(s["subcommand"] == subcommand);
  CHECK(s["code_version"] == meta.code_version);
  CHECK(s["seed"].get<std::uint64_t>() == meta.seed);
  CHECK(s["units"]["length_unit_m"].get<double>() == meta.units.length_m);
  CHECK(s["units"]["paper_length_in_R_u"].get<double>() == doctest::Approx(0.18 / 0.105));
  REQUIRE(s["parameters"].is_object());
  CHECK(s["parameters"].size() == meta.parameters.size());
  for (const auto& [name, value] : meta.parameters)
    std::visit([&, n = name](const auto& v) { CHECK_MESSAGE(s["parameters"][n] == json(v), "parameter " << n); }, value);
}

using edwards::testing::small_packing;

fdt_parameters small_fdt(const std::string& output) {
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

}  // namespace

TEST_CASE("summary_writer: header, null for NaN, JSON pointers, paper units, atomic write") {
  scratch_dir dir;
  io::run_metadata meta;
  meta.subcommand = "test";
  meta.seed = 42;
  meta.set("alpha", 1.5).set("name", std::string("x")).set("count", std::int64_t{3});
  summary_writer w(meta);
  w.value_error("/a/b", 1.0, std::nan("")).integer("/rows/0/n", 7).integer("/rows/1/n", 8);
  w.quantity("/t", 5.04, 1.0, "temperature").quantity_in("/m", "large", 2.94, 0.0, "force");
  CHECK_THROWS_WITH_AS(w.number("no-slash", 1.0), doctest::Contains("pointer 'no-slash'"), std::invalid_argument);
  const auto path = dir.file("x.summary.json");
  w.write(path);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  const auto s = read_json(path);
  CHECK(s["schema"] == "edwards.summary/1");
  CHECK(s["subcommand"] == "test");
  CHECK(s["seed"] == 42);
  CHECK(s["parameters"]["alpha"] == 1.5);
  CHECK(s["parameters"]["name"] == "x");
  CHECK(s["parameters"]["count"] == 3);
  CHECK(s["a"]["b"]["value"] == 1.0);
  CHECK(s["a"]["b"]["error"].is_null());
  CHECK(s["rows"].is_array());
  CHECK(s["rows"][1]["n"] == 8);
  // The paper's length is 1.714 R1: a temperature (length^3) / 5.04, a force (length^2) / 2.94.
  const double l = 0.18 / 0.105;
  CHECK(s["t_paper_units"]["value"].get<double>() == doctest::Approx(5.04 / (l * l * l)));
  CHECK(s["m_paper_units"]["large"]["value"].get<double>() == doctest::Approx(2.94 / (l * l)));
  CHECK(summary_path("dir/fdt.h5") == "dir/fdt.summary.json");
  CHECK(summary_path("out") == "out.summary.json");

  // embed: another summary's content, or a note when it is missing.
  summary_writer e(meta);
  e.embed("/stages/x", path).embed("/stages/gone", dir.file("none.json"));
  e.write(dir.file("all.json"));
  const auto all = read_json(dir.file("all.json"));
  CHECK(all["stages"]["x"]["summary"]["a"]["b"]["value"] == 1.0);
  CHECK(all["stages"]["gone"]["summary"].is_null());
  CHECK(all["stages"]["gone"]["note"] == "missing");
}

TEST_CASE("pack's summary holds the measured packing recorded in its snapshot") {
  scratch_dir dir;
  packing_parameters pp;
  pp.grains = 32;
  pp.seed = 5;
  const auto pk = prepare_packing(pp);
  auto meta = io::run_metadata::from_command_line(0, nullptr, "pack");
  meta.seed = pp.seed;
  record_packing(meta, pp, pk.report);
  const auto h5 = dir.file("packing.h5");
  io::write_snapshot(h5, pk.state, pk.box, 0, 0.0, meta);
  write_packing_summary(h5, pk.report, meta);
  const auto s = read_json(summary_path(h5));
  check_header(s, h5, "pack");
  check_same(s["volume_fraction"], attribute(h5, "/parameters", "measured_fraction"), "volume_fraction");
  check_same(s["pressure"], attribute(h5, "/parameters", "measured_pressure"), "pressure");
  check_same(s["coordination"], attribute(h5, "/parameters", "coordination"), "coordination");
  CHECK(s["pressure_mpa"].get<double>() == doctest::Approx(attribute(h5, "/parameters", "measured_pressure") * 29e3));
}

TEST_CASE("shear's summary holds the file's /results") {
  scratch_dir dir;
  shear_parameters p;
  p.steps = 400;
  p.shear_rate = 1e-3;
  p.output = dir.file("shear.h5");
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  const auto sum = run_shear(small_packing(), p, io::run_metadata::from_command_line(0, nullptr, "shear"));
  REQUIRE_FALSE(sum.interrupted);
  const auto& h5 = p.output;
  const auto s = read_json(summary_path(h5));
  check_header(s, h5, "shear");
  check_same(s["pressure_during_shear"]["value"], attribute(h5, "/results", "pressure"), "pressure");
  check_same(s["pressure_during_shear"]["error"], attribute(h5, "/results", "pressure_error"), "pressure error");
  check_same(s["energy_shear"]["value"], attribute(h5, "/results", "energy_mean"), "energy");
  check_same(s["energy_shear"]["error"], attribute(h5, "/results", "energy_mean_error"), "energy error");
  check_same(s["energy_shear_sd"], attribute(h5, "/results", "energy_sd"), "energy sd");
  check_same(s["coordination"]["value"], attribute(h5, "/results", "coordination"), "coordination");
  for (const auto* sp : {"large", "small"})
    check_same(s["t_kin_x"][sp]["value"], attribute(h5, std::string("/results/kinetic/") + sp, "T_kin_x"), "T_kin_x");
  // The velocity profile is a result (a function of z), not a time series: under /results/series.
  CHECK(io::read_dataset(h5, "/results/series/velocity_profile/value").cols() == 10);
  CHECK(io::read_series(h5, "velocity_profile").samples() == 1);
}

TEST_CASE("fdt's summary holds the file's /results: T_dyn per force and species in both windows and units, ratios, "
          "T_kin, <E>, pressure; the same seed gives the same summary") {
  scratch_dir dir;
  const auto p = small_fdt(dir.file("fdt.h5"));
  const auto sum = run_fdt(small_packing(), p, io::run_metadata::from_command_line(0, nullptr, "fdt"));
  REQUIRE_FALSE(sum.interrupted);
  const auto& h5 = p.output;
  const auto s = read_json(summary_path(h5));
  check_header(s, h5, "fdt");
  CHECK(s["output"] == h5);
  REQUIRE(s["forces"].size() == 2);
  for (std::size_t j = 0; j < 2; ++j) {
    const auto g = fmt::format("/results/f{}", j);
    const auto& f = s["forces"][j];
    check_same(f["force"], attribute(h5, g, "force"), "force");
    check_same(f["force_paper_units"], attribute(h5, g, "force_paper"), "force in paper units");
    for (const auto* sp : {"large", "small"}) {
      const auto gs = g + "/" + sp;
      const auto& a = f["species"][sp];
      const std::string what = fmt::format("f{} {}", j, sp);
      check_same(a["t_dyn"]["value"], attribute(h5, gs, "T_dyn"), what + " T_dyn");
      check_same(a["t_dyn"]["error"], attribute(h5, gs, "T_dyn_error"), what + " T_dyn error");
      CHECK(a["t_dyn_paper_units"]["value"].get<double>() == doctest::Approx(attribute(h5, gs, "T_dyn_paper")).epsilon(1e-12));
      check_same(a["t_dyn_auto"]["value"], attribute(h5, gs, "T_dyn_auto"), what + " T_dyn auto");
      check_same(a["t_dyn_auto"]["error"], attribute(h5, gs, "T_dyn_auto_error"), what + " T_dyn auto error");
      check_same(a["window"]["t_min"], attribute(h5, gs, "t_min"), what + " t_min");
      check_same(a["t_dyn_auto_window"]["t_min"], attribute(h5, gs, "T_dyn_auto_t_min"), what + " auto t_min");
      CHECK(a["window_consistent"].get<bool>() == (attribute(h5, gs, "window_consistent") != 0));
      // The stored fit (a result series) is the same number again.
      CHECK(io::read_series(h5, fmt::format("f{}_fdt_temperature_{}", j, sp)).values(0, 0) ==
            a["t_dyn"]["value"].get<double>());
    }
    check_same(f["species_ratio"]["value"], attribute(h5, g, "species_ratio"), "species ratio");
    check_same(f["species_ratio"]["error"], attribute(h5, g, "species_ratio_error"), "species ratio error");
    check_same(f["species_ratio_auto"]["value"], attribute(h5, g, "species_ratio_auto"), "species ratio auto");
  }
  // The headline is force 0.
  CHECK(s["t_dyn"]["large"] == s["forces"][0]["species"]["large"]["t_dyn"]);
  CHECK(s["species_ratio"] == s["forces"][0]["species_ratio"]);
  for (const auto* sp : {"large", "small"}) {
    const auto& r = s["force_ratios"][0]["species"][sp];
    check_same(r["value"], attribute(h5, std::string("/results/force_ratio_f0_f1/") + sp, "ratio"), "force ratio");
    check_same(r["z"], attribute(h5, std::string("/results/force_ratio_f0_f1/") + sp, "z"), "force ratio z");
    check_same(s["t_kin_x"][sp]["value"], attribute(h5, std::string("/results/kinetic/") + sp, "T_kin_x"), "T_kin");
    check_same(s["t_kin_x"][sp]["error"], attribute(h5, std::string("/results/kinetic/") + sp, "T_kin_x_error"),
               "T_kin error");
  }
  check_same(s["energy_shear"]["value"], attribute(h5, "/results", "energy_mean"), "energy");
  check_same(s["energy_shear"]["error"], attribute(h5, "/results", "energy_mean_error"), "energy error");
  CHECK(s["energy_shear_paper_units"]["value"].get<double>() ==
        doctest::Approx(attribute(h5, "/results", "energy_mean_paper")).epsilon(1e-12));
  check_same(s["pressure_during_shear"]["value"], attribute(h5, "/results", "pressure"), "pressure");
  CHECK(s["pressure_during_shear_mpa"]["value"].get<double>() ==
        doctest::Approx(attribute(h5, "/results", "pressure") * 29e3).epsilon(1e-12));
  // Lag series are results, not run time series: only the background stays in /observables.
  CHECK(io::read_dataset(h5, "/results/series/f0_msd/value").rows() == 8);
  CHECK(io::read_dataset(h5, "/observables/energy/value").rows() > 1);

  // Same seed, same numbers (the header's time and the run's seconds aside).
  const auto q = small_fdt(dir.file("again.h5"));
  run_fdt(small_packing(), q, io::run_metadata::from_command_line(0, nullptr, "fdt"));
  auto a = s, b = read_json(summary_path(q.output));
  for (auto* x : {&a, &b})
    for (const auto* key : {"creation_time", "seconds", "output", "parameters"}) x->erase(key);
  CHECK(a == b);
}
