// `edwards sweep`: a tiny sweep (64 grains, two shear rates, three short origins) runs every point
// as a child process and writes one row per point to the table, the HDF5 summary and
// sweep.summary.json; a grains sweep prepares a packing per size (or takes them, --packings) and
// passes --trajectories and --control-variate on; bad options are refused before any child runs,
// with a message naming the option or field.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "edwards/io/trajectory_writer.hpp"

namespace fs = std::filesystem;

namespace {

struct outcome {
  int code;
  std::string output;  // stdout and stderr
};

outcome run_edwards(const std::string& args, const std::string& name) {
  fs::create_directories(SWEEP_WORK_DIR);
  const auto log = fs::path(SWEEP_WORK_DIR) / (name + ".out");
  const int status = std::system(fmt::format("'{}' {} > '{}' 2>&1", EDWARDS_BINARY, args, log.string()).c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("a tiny rate sweep writes every point to the table and the summary") {
  const auto dir = fs::path(SWEEP_WORK_DIR) / "rate";
  fs::remove_all(dir);
  // Rates 10 and 20 times the paper's, so the short windows take few steps; twin runs, one force.
  // Two threads for two points at a time: each child gets one (run_all's share).
  const auto r = run_edwards(fmt::format("--threads 2 sweep --parameter rate --values 1e-3 2e-3 --grains 64 --origins 3 "
                                     "--window-strain 0.02 --transient-strain 0.01 --lags 10 -f 1e-4 --twin "
                                     "-j 2 -d '{}' --no-figures",
                                     dir.string()),
                         "rate");
  INFO(r.output);
  REQUIRE(r.code == 0);
  for (const char* f : {"packing.h5", "point_00.h5", "point_01.h5", "sweep.csv", "sweep.md", "sweep.h5"})
    CHECK(fs::exists(dir / f));

  const std::string h5 = (dir / "sweep.h5").string();
  const Eigen::MatrixXd value = edwards::io::read_dataset(h5, "/sweep/value");
  REQUIRE(value.size() == 2);
  CHECK(value(0) == 1e-3);
  CHECK(value(1) == 2e-3);
  CHECK(std::get<std::string>(edwards::io::read_attribute(h5, "/sweep", "parameter")) == "rate");
  CHECK(std::get<std::int64_t>(edwards::io::read_attribute(h5, "/sweep", "failed_points")) == 0);
  // Every point has a finite T_dyn with an error for both species, a kinetic temperature and
  // all its origins; its value is the one the point's own file holds.
  for (const char* sp : {"large", "small"}) {
    const Eigen::MatrixXd t = edwards::io::read_dataset(h5, fmt::format("/sweep/T_dyn_{}", sp));
    const Eigen::MatrixXd e = edwards::io::read_dataset(h5, fmt::format("/sweep/T_dyn_{}_error", sp));
    const Eigen::MatrixXd k = edwards::io::read_dataset(h5, fmt::format("/sweep/T_kin_x_{}", sp));
    REQUIRE(t.size() == 2);
    for (int p = 0; p < 2; ++p) {
      CHECK(std::isfinite(t(p)));
      CHECK(e(p) > 0.0);
      CHECK(k(p) > 0.0);
      const Eigen::MatrixXd ke = edwards::io::read_dataset(h5, fmt::format("/sweep/T_kin_x_{}_error", sp));
      CHECK(ke(p) > 0.0);
      CHECK(ke(p) < k(p));
      const auto point = (dir / fmt::format("point_{:02d}.h5", p)).string();
      CHECK(t(p) == std::get<double>(edwards::io::read_attribute(point, fmt::format("/results/f0/{}", sp), "T_dyn")));
    }
  }
  const Eigen::MatrixXd origins = edwards::io::read_dataset(h5, "/sweep/origins");
  CHECK(origins(0) == 3.0);
  CHECK(origins(1) == 3.0);

  // The CSV: a header and one line per point, in order; the Markdown table has both values.
  std::istringstream csv(read_text(dir / "sweep.csv"));
  std::string header, line;
  std::getline(csv, header);
  CHECK(header.rfind("value,T_dyn_large,", 0) == 0);
  int rows = 0;
  while (std::getline(csv, line))
    if (!line.empty()) {
      CHECK(std::stod(line.substr(0, line.find(','))) == doctest::Approx(value(rows)));
      ++rows;
    }
  CHECK(rows == 2);
  const auto md = read_text(dir / "sweep.md");
  CHECK(md.find("| 0.001 |") != std::string::npos);
  CHECK(md.find("| 0.002 |") != std::string::npos);

  // sweep.summary.json: one row per point with the table's numbers as sweep.h5 holds them, every
  // point's own fdt summary beside its file, and the header.
  const auto summary = nlohmann::json::parse(read_text(dir / "sweep.summary.json"));
  CHECK(summary["schema"] == "edwards.summary/1");
  CHECK(summary["subcommand"] == "sweep");
  CHECK(summary["seed"] == 1);
  CHECK(summary["parameters"]["parameter"] == "rate");
  CHECK(summary["failed_points"] == 0);
  REQUIRE(summary["rows"].size() == 2);
  for (int p = 0; p < 2; ++p) {
    const auto& row = summary["rows"][p];
    CHECK(row["status"] == "ok");
    CHECK(row["value"].get<double>() == value(p));
    CHECK(row["value_paper"].get<double>() == edwards::io::read_dataset(h5, "/sweep/value_paper")(p));
    for (const char* sp : {"large", "small"}) {
      CHECK(row[fmt::format("T_dyn_{}", sp)]["value"].get<double>() ==
            edwards::io::read_dataset(h5, fmt::format("/sweep/T_dyn_{}", sp))(p));
      CHECK(row[fmt::format("T_dyn_{}", sp)]["error"].get<double>() ==
            edwards::io::read_dataset(h5, fmt::format("/sweep/T_dyn_{}_error", sp))(p));
    }
    CHECK(row["species_ratio"]["value"].get<double>() == edwards::io::read_dataset(h5, "/sweep/species_ratio")(p));
    const auto point = nlohmann::json::parse(read_text(row["summary"].get<std::string>()));
    CHECK(point["subcommand"] == "fdt");
    CHECK(point["command_line"].get<std::string>().find("--threads 1 fdt") != std::string::npos);
    CHECK(point["t_dyn"]["large"]["value"] == row["T_dyn_large"]["value"]);
  }
}

TEST_CASE("a grains sweep prepares one packing per size and passes --trajectories to every point") {
  // Two sizes, two trajectories each (errors over origins: fewer than 4), the control variate on;
  // then the same sweep on the packings already made (--packings), which must give the same table.
  const auto dir = fs::path(SWEEP_WORK_DIR) / "grains";
  fs::remove_all(dir);
  const std::string common = "--parameter grains --values 16 32 --origins 2 --window-strain 0.02 --transient-strain 0.01 "
                             "--lags 10 -f 1e-4 --twin --control-variate --trajectories 2 --rate 1e-3 -j 2 --no-figures";
  const auto r = run_edwards(fmt::format("sweep {} -d '{}'", common, dir.string()), "grains");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string h5 = (dir / "sweep.h5").string();
  for (int p = 0; p < 2; ++p) {
    const auto packing = (dir / fmt::format("packing_{:02d}.h5", p)).string();
    CHECK(std::get<std::int64_t>(edwards::io::read_attribute(packing, "/parameters", "grains")) == 16 * (p + 1));
    const auto point = (dir / fmt::format("point_{:02d}.h5", p)).string();
    CHECK(std::get<std::int64_t>(edwards::io::read_attribute(point, "/results", "trajectories")) == 2);
    CHECK(edwards::io::read_dataset(h5, "/sweep/origins")(p) == 4.0);  // 2 trajectories x 2 origins
  }
  const auto summary = nlohmann::json::parse(read_text(dir / "sweep.summary.json"));
  CHECK(summary["parameters"]["trajectories"] == 2);
  CHECK(summary["parameters"]["control_variate"] == 1);
  REQUIRE(summary["rows"].size() == 2);
  const auto point = nlohmann::json::parse(read_text(summary["rows"][1]["summary"].get<std::string>()));
  CHECK(point["command_line"].get<std::string>().find("--control-variate") != std::string::npos);
  CHECK(summary["rows"][1]["T_kin_x_small"]["error"].get<double>() > 0.0);

  const auto again = fs::path(SWEEP_WORK_DIR) / "grains-again";
  fs::remove_all(again);
  const auto r2 = run_edwards(fmt::format("sweep {} -d '{}' --packings '{}' '{}'", common, again.string(),
                                          (dir / "packing_00.h5").string(), (dir / "packing_01.h5").string()),
                              "grains_again");
  INFO(r2.output);
  REQUIRE(r2.code == 0);
  CHECK_FALSE(fs::exists(again / "packing_00.h5"));
  for (const char* c : {"T_dyn_large", "T_dyn_small", "T_kin_x_small", "energy_mean"})
    CHECK(edwards::io::read_dataset((again / "sweep.h5").string(), fmt::format("/sweep/{}", c))(1) ==
          edwards::io::read_dataset(h5, fmt::format("/sweep/{}", c))(1));
  // Packings in the wrong order: refused, naming the file's grains and the value.
  const auto r3 = run_edwards(fmt::format("sweep {} -d '{}' --packings '{}' '{}'", common, again.string(),
                                          (dir / "packing_01.h5").string(), (dir / "packing_00.h5").string()),
                              "grains_swapped");
  INFO(r3.output);
  CHECK(r3.code != 0);
  CHECK(r3.output.find("prepared with grains = 32, not --values[0] = 16") != std::string::npos);
}

TEST_CASE("bad sweep options are refused naming the option or field") {
  const auto dir = (fs::path(SWEEP_WORK_DIR) / "refused").string();
  const std::string tiny = fmt::format(" --grains 64 --origins 3 -d '{}' --no-figures", dir);
  struct refusal {
    std::string args, name, mentions;
  };
  const refusal cases[] = {
      {"sweep --parameter temperature --values 1", "unknown_parameter", "--parameter"},
      {"sweep --parameter rate", "no_values", "--values"},
      {"sweep --parameter rate --values 1e-4 -1e-4" + tiny, "negative_rate", "shear_rate"},
      {"sweep --parameter eta-n --values -0.5" + tiny, "negative_eta", "eta_n"},
      {"sweep --parameter restitution --values 0.5 1.5" + tiny, "restitution_above_one", "restitution"},
      {"sweep --parameter friction --values -0.1" + tiny, "negative_friction", "friction"},
      {"sweep --parameter pressure --values 0" + tiny, "zero_pressure", "target_pressure"},
      {"sweep --parameter pressure --values 1e-4 --input some.h5" + tiny, "pressure_with_input", "--input"},
      {"sweep --parameter grains --values 100 --input some.h5" + tiny, "grains_with_input", "--input"},
      {"sweep --parameter grains --values 100.5" + tiny, "fractional_grains", "grains = 100.5"},
      {"sweep --parameter grains --values 4" + tiny, "too_few_grains", "grains = 4"},
      {"sweep --parameter grains --values 16 32 --packings a.h5" + tiny, "packings_count", "--packings"},
      {"sweep --parameter rate --values 1e-4 --packings a.h5" + tiny, "packings_for_rate", "--packings"},
      {"sweep --parameter grains --values 16 --packings missing.h5" + tiny, "packings_missing", "--packings[0]"},
      {"sweep --parameter rate --values 1e-4 --grains 64 --origins 1 -d '" + dir + "'", "one_origin", "origins"},
      {"sweep --parameter rate --values 1e-4 --grains 64 --lags 2 -d '" + dir + "'", "two_lags", "lags"},
  };
  for (const auto& c : cases) {
    const auto r = run_edwards(c.args, c.name);
    INFO(c.args, "\n", r.output);
    CHECK(r.code != 0);
    CHECK(r.output.find(c.mentions) != std::string::npos);
  }
  // Refused before any child ran: no packing was prepared.
  CHECK_FALSE(fs::exists(fs::path(dir) / "packing.h5"));
}
