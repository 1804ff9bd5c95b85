// A scaled-down `edwards anneal` (32 grains, short stages): the whole protocol A -> B -> paths,
// scan, second route and quench, its output file, and its contract.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/rng.hpp"
#include "edwards/ensembles/blocked_state.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/anneal.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/summary.hpp"
#include "auxiliary_support.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

using edwards::testing::scratch_dir;

using edwards::testing::auxiliary_packing;
using edwards::testing::synthetic_reference;

// The paper's temperatures in units of this packing: the 200-grain run at 10 MPa has
// T_aux_A = 0.017 <f>^2 and T*_A = 7 <E>, T_dyn = 0.0125 <E>; keep those ratios. The path order
// t_star_first lowers T* while T_aux = T_aux_A still lets the packing rearrange.
anneal_parameters small_protocol(double f_mean, double e0, const std::string& output) {
  anneal_parameters p;
  const double f2 = f_mean * f_mean;
  p.t_star_a = 7.0 * e0;
  p.t_aux_a = 0.017 * f2;
  p.t_star_b = 0.07 * e0;
  p.t_aux_b = p.t_aux_a;
  p.t_aux_final = 1e-8 * f2;
  p.quench_temperature = 1e-8 * f2;
  p.t_dyn = 0.0125 * e0;
  p.path_order = "t_star_first";
  p.equilibrate_steps = 3000;
  p.anneal_steps = 3000;
  p.path_steps = 12000;
  p.quench_steps = 10000;
  p.scan_points = 5;
  p.scan_factor = 10.0;
  p.output = output;
  p.control.progress_seconds = 0.0;
  return p;
}

}  // namespace

// One run shared by the test cases below (doctest would rerun a test case per SUBCASE).
struct experiment {
  scratch_dir dir;
  io::loaded_packing start = auxiliary_packing();
  blocked_state_report initial = report_blocked_state(start.state, start.box);
  shear_reference ref = synthetic_reference(initial.energy);
  anneal_parameters p = small_protocol(initial.mean_contact_force, initial.energy, dir.file("anneal.h5"));
  anneal_summary sum;
  experiment() {
    io::run_metadata meta;
    meta.command_line = "test_anneal_experiment";
    sum = run_anneal(start, ref, p, meta);
  }
};

const experiment& shared() {
  static const experiment e;
  return e;
}

TEST_CASE("Scaled-down anneal runs every stage: paths 1-3, the scan and route 2") {
  const auto& [dir, start, initial, ref, p, sum] = shared();
  REQUIRE(initial.energy > 0.0);
  REQUIRE_FALSE(sum.interrupted);
  // Paths 1-3, four scan endpoints (the middle one is path 1), route 2 and route 1 again from A.
  REQUIRE(sum.paths.size() == 9);
  CHECK(sum.steps_total == 2 * 3000 + 7 * (12000 + 10000) + 2 * (3000 + 12000 + 10000));
  CHECK(sum.has_route2);
  CHECK(sum.path_independence.error > 0.0);
}

TEST_CASE("Scaled-down anneal: every path ends blocked (max |F_a| / <f> below the bound), still jammed") {
  const auto& [dir, start, initial, ref, p, sum] = shared();
  (void)dir, (void)start, (void)initial;
  {
    for (const auto& r : sum.paths) {
      INFO(r.name);
      CHECK(r.report.blocked());
      CHECK(r.report.max_force_ratio <= p.blocked_tolerance);
      CHECK(r.report.unbalanced_fraction == 0.0);
      CHECK(r.report.contacts > 3 * 32);
      CHECK(r.z_score == doctest::Approx(ref.z_score(r.report.energy)));
      CHECK(r.percentile == doctest::Approx(ref.percentile(r.report.energy)));
    }
  }
}

// (T* endpoint, E at the end of the T* stage) of the paths that branch from B, sorted by T*. The
// T* stage of each path (T* from T*_B to its endpoint at T_aux = T_aux_A held) ends with a sample
// at its last step.
namespace {
std::vector<std::pair<double, double>> endpoint_energies(const anneal_parameters& p, const anneal_summary& sum) {
  const std::uint64_t branch_step = p.equilibrate_steps + p.anneal_steps;
  const auto first = static_cast<long long>(branch_step + p.path_steps / 2);
  std::vector<std::pair<double, double>> te;
  for (const auto& r : sum.paths) {
    if (!r.from_branch_point || r.replica) continue;
    const auto s = io::read_series(p.output, r.name);
    const auto it = std::find(s.step.begin(), s.step.end(), first);
    REQUIRE(it != s.step.end());
    const auto row = it - s.step.begin();
    CHECK(s.values(row, 4) == doctest::Approx(r.t_star_end));  // T_star column
    CHECK(s.values(row, 5) == doctest::Approx(p.t_aux_b));     // T_aux column
    te.emplace_back(r.t_star_end, s.values(row, 0));
  }
  std::sort(te.begin(), te.end());
  return te;
}
}  // namespace

TEST_CASE("Scaled-down anneal: at fixed T_aux the sampled E increases with T* (Edwards measure exp(-E/T*))") {
  const auto& [dir, start, initial, ref, p, sum] = shared();
  (void)initial;
  // In equilibrium d<E>/dT* = var(E) / T*^2 > 0. The E that ends each path's T* stage is compared
  // across 7 endpoints 100 apart in T*. One configuration per endpoint is a noisy estimate of <E>,
  // so the test asks, in each of 4 runs (seeds 1-4), for the mean of the two lowest endpoints below
  // that of the two highest, and, over the 4 runs' 84 pairs of endpoints, for at least 2/3 in order
  // (a random order gives 1/2 +- 0.08). One run alone is too few: with the thermostat's ziggurat
  // normals, seeds 1-8 gave 13, 18, 21, 17, 18, 15, 21 and 21 of 21 pairs in order (0.62 to 1; a
  // random order, 1/2 +- 0.16). Branches share their noise (common random numbers), which keeps
  // neighbouring endpoints comparable.
  // Not asserted: the same order of the final, quenched E. The anneal of T_aux ends in minima of
  // E_block with F != 0 (non-stationary points of E), and the quench from there picks one of a few
  // nearby blocked states whatever T* was (see the experiment's summary).
  int ordered = 0, pairs = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    INFO("seed ", seed);
    anneal_summary other;
    anneal_parameters q = p;
    if (seed > 1) {
      q.seed = seed;
      q.output = dir.file("anneal_seed" + std::to_string(seed) + ".h5");
      io::run_metadata meta;
      meta.command_line = "test_anneal_experiment";
      other = run_anneal(start, ref, q, meta);
    }
    const auto te = endpoint_energies(q, seed > 1 ? other : sum);
    const auto n = te.size();
    REQUIRE(n == 7);
    CHECK(0.5 * (te[0].second + te[1].second) < 0.5 * (te[n - 1].second + te[n - 2].second));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j, ++pairs) ordered += te[i].second < te[j].second ? 1 : 0;
  }
  CHECK(pairs == 84);
  CHECK(3 * ordered >= 2 * pairs);
}

TEST_CASE("Scaled-down anneal: the file holds the frames, every series, the results and every parameter") {
  const auto& [dir, start, initial, ref, p, sum] = shared();
  (void)dir, (void)start, (void)initial;
  {
    const std::string f = p.output;
    CHECK(io::snapshot_frames(f) == 3 + static_cast<int>(sum.paths.size()));  // start, A, B, one per path
    std::vector<std::string> names = {"trunk", "shear_energy"};
    for (const auto& r : sum.paths) names.push_back(r.name);
    for (const auto& name : names) {
      INFO(name);
      const auto s = io::read_series(f, name);
      CHECK(s.samples() > 0);
      if (name != "shear_energy") {
        CHECK(s.columns == std::vector<std::string>{"E", "E_block", "unbalanced_fraction", "max_force_ratio", "T_star",
                                                    "T_aux", "kinetic_temperature"});
        CHECK(std::is_sorted(s.step.begin(), s.step.end()));
      }
    }
    for (const auto& r : sum.paths) {
      INFO(r.name);
      const auto s = io::read_series(f, r.name);
      CHECK(s.values(s.samples() - 1, 0) == doctest::Approx(r.report.energy).epsilon(1e-12));  // last = final state
      const auto g = "/results/paths/" + r.name;
      CHECK(std::get<double>(io::read_attribute(f, g, "E")) == r.report.energy);
      CHECK(std::get<std::int64_t>(io::read_attribute(f, g, "blocked")) == 1);
      const auto frame = io::read_snapshot(f, r.frame);
      CHECK(report_blocked_state(frame.state, frame.box).energy == doctest::Approx(r.report.energy).epsilon(1e-9));
    }
    CHECK(io::read_dataset(f, "/results/endpoints").rows() == static_cast<Eigen::Index>(sum.paths.size()));
    CHECK(std::get<double>(io::read_attribute(f, "/results", "energy_mean")) == ref.energy_mean.value);
    CHECK(std::get<double>(io::read_attribute(f, "/results", "T_dyn")) == p.t_dyn);
    (void)io::read_attribute(f, "/results/T_Edw", "T_Edw");
    (void)io::read_attribute(f, "/results/path_independence", "z");
    const auto m = io::read_packing(f).meta;
    CHECK(m.subcommand == "anneal");
    const auto num = [&](const char* key) { return std::get<double>(*m.find(key)); };
    const auto integer = [&](const char* key) { return std::get<std::int64_t>(*m.find(key)); };
    CHECK(num("t_star_a") == p.t_star_a);
    CHECK(num("t_aux_a") == p.t_aux_a);
    CHECK(num("t_star_b") == p.t_star_b);
    CHECK(num("t_aux_b") == p.t_aux_b);
    CHECK(num("t_aux_final") == p.t_aux_final);
    CHECK(num("quench_temperature") == p.quench_temperature);
    CHECK(num("t_dyn") == p.t_dyn);
    CHECK(num("path2_factor") == p.path2_factor);
    CHECK(num("dt") == p.dt);
    CHECK(num("gamma") == p.gamma);
    CHECK(num("blocked_tolerance") == p.blocked_tolerance);
    CHECK(num("scan_factor") == p.scan_factor);
    CHECK(integer("equilibrate_steps") == 3000);
    CHECK(integer("path_steps") == 12000);
    CHECK(integer("quench_steps") == 10000);
    CHECK(integer("scan_points") == 5);
    CHECK(integer("second_route") == 1);
    CHECK(std::get<std::string>(*m.find("path_order")) == "t_star_first");
    CHECK(num("endpoint_path2") == doctest::Approx(p.t_dyn / p.path2_factor));
    CHECK(num("endpoint_scan5") == doctest::Approx(p.t_dyn * p.scan_factor));

    // summary.json beside it: the header and the numbers of /results, read back from the file.
    std::ifstream in(summary_path(f));
    REQUIRE(in.good());
    const auto js = nlohmann::json::parse(in);
    CHECK(js["schema"] == "edwards.summary/1");
    CHECK(js["subcommand"] == "anneal");
    CHECK(js["seed"].get<std::uint64_t>() == m.seed);
    CHECK(js["code_version"] == m.code_version);
    CHECK(js["parameters"]["t_star_a"].get<double>() == num("t_star_a"));
    CHECK(js["t_dyn"]["value"].get<double>() == std::get<double>(io::read_attribute(f, "/results", "T_dyn")));
    CHECK(js["energy_shear"]["value"].get<double>() == std::get<double>(io::read_attribute(f, "/results", "energy_mean")));
    CHECK(js["energy_shear"]["error"].get<double>() ==
          std::get<double>(io::read_attribute(f, "/results", "energy_mean_error")));
    CHECK(js["t_edw_found"].get<bool>() == (std::get<std::int64_t>(io::read_attribute(f, "/results/T_Edw", "found")) != 0));
    CHECK(js["path_independence"]["z"].get<double>() ==
          std::get<double>(io::read_attribute(f, "/results/path_independence", "z")));
    REQUIRE(js["paths"].size() == sum.paths.size());
    for (const auto& jp : js["paths"]) {
      const auto g = "/results/paths/" + jp["name"].get<std::string>();
      CHECK(jp["energy"].get<double>() == std::get<double>(io::read_attribute(f, g, "E")));
      CHECK(jp["t_star_end"].get<double>() == std::get<double>(io::read_attribute(f, g, "T_star_end")));
      CHECK(jp["z_score"].get<double>() == std::get<double>(io::read_attribute(f, g, "z_score")));
      CHECK(jp["blocked"].get<bool>() == (std::get<std::int64_t>(io::read_attribute(f, g, "blocked")) != 0));
    }
  }
}

TEST_CASE("run_anneal refuses a missing T_dyn and bad parameters before writing anything") {
  scratch_dir dir;
  const auto start = auxiliary_packing();
  const auto ref = synthetic_reference(1e-3);  // no species: no T_dyn
  anneal_parameters p;
  p.output = dir.file("refused.h5");
  CHECK_THROWS_WITH_AS((void)run_anneal(start, ref, p, {}), doctest::Contains("t_dyn"), std::invalid_argument);
  p.t_dyn = 1e-5;
  p.scan_points = 1;
  CHECK_THROWS_WITH_AS((void)run_anneal(start, ref, p, {}), doctest::Contains("scan_points"), std::invalid_argument);
  CHECK_FALSE(std::filesystem::exists(p.output));
}
