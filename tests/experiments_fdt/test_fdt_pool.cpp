// edwards::pool_fdt on small fdt runs: one input gives its run's own numbers bit for bit (the
// rows read back, the twin difference and the analyzer are the run's), two runs pool into one
// analysis grouped by trajectory whose per-run analyses are each run's own, runs with different
// force sets pool per force over the runs that ran it, and runs that do not share a protocol,
// interrupted runs and repeated inputs are refused naming what differs.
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
#include "edwards/protocols/summary.hpp"
#include "packing_support.hpp"
#include "test_support.hpp"

using namespace edwards;

namespace {

using edwards::testing::scratch_dir;

using edwards::testing::small_packing;

// Two trajectories of three short origins each: ~8000 steps of 32 grains.
fdt_parameters small_run(const std::string& output, std::uint64_t seed) {
  fdt_parameters p;
  p.transient_strain = 0.005;
  p.origins = 3;
  p.window_strain = 0.01;
  p.lags = 8;
  p.forces = {1.7e-5, 2.6e-5};
  p.twin = true;
  p.control_variate = true;
  p.trajectories = 2;
  p.seed = seed;
  p.output = output;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  return p;
}

io::run_metadata meta_of(const char* sub) {
  io::run_metadata m;
  m.subcommand = sub;
  return m;
}

void check_same(const fdt_result& a, const fdt_result& b) {
  REQUIRE(a.components.size() == b.components.size());
  CHECK(a.realisations == b.realisations);
  CHECK(a.groups == b.groups);
  for (std::size_t c = 0; c < a.components.size(); ++c) {
    CHECK(a.components[c].temperature.value == b.components[c].temperature.value);
    CHECK(a.components[c].temperature.error == b.components[c].temperature.error);
    CHECK(a.components[c].automatic_temperature.value == b.components[c].automatic_temperature.value);
  }
}

}  // namespace

TEST_CASE("pool_fdt: one run pooled is that run, two runs pool by trajectory with each run alone as its own") {
  scratch_dir dir;
  const auto a = run_fdt(small_packing(), small_run(dir.file("a.h5"), 11), meta_of("fdt"));
  const auto b = run_fdt(small_packing(), small_run(dir.file("b.h5"), 12), meta_of("fdt"));

  fdt_pool_parameters one;
  one.inputs = {dir.file("a.h5")};
  one.output = dir.file("one.h5");
  const auto p1 = pool_fdt(one, meta_of("pool"));
  REQUIRE(p1.per_force.size() == a.per_force.size());
  for (std::size_t j = 0; j < a.per_force.size(); ++j) {
    CHECK(p1.per_force[j].force == a.per_force[j].force);
    check_same(p1.per_force[j].fdt, a.per_force[j].fdt);
    REQUIRE(p1.per_force[j].trajectories.size() == a.per_force[j].trajectories.size());
    for (std::size_t t = 0; t < a.per_force[j].trajectories.size(); ++t)
      check_same(p1.per_force[j].trajectories[t], a.per_force[j].trajectories[t]);
    CHECK(p1.per_force[j].runs.empty());
  }
  CHECK(p1.energy_mean == a.energy_mean);
  CHECK(p1.kinetic_temperature_x == a.kinetic_temperature_x);

  fdt_pool_parameters two;
  two.inputs = {dir.file("a.h5"), dir.file("b.h5")};
  two.output = dir.file("two.h5");
  const auto p2 = pool_fdt(two, meta_of("pool"));
  CHECK(p2.trajectories == 4);
  CHECK(p2.runs == 2);
  for (std::size_t j = 0; j < a.per_force.size(); ++j) {
    const auto& f = p2.per_force[j];
    CHECK(f.fdt.groups == 4);
    CHECK(f.fdt.realisations == 12);
    CHECK(f.trajectories.size() == 4);
    REQUIRE(f.runs.size() == 2);
    check_same(f.runs[0], a.per_force[j].fdt);
    check_same(f.runs[1], b.per_force[j].fdt);
    // The pooled estimate is neither run's: the rows of both are in it.
    CHECK(f.fdt.components[0].temperature.value != a.per_force[j].fdt.components[0].temperature.value);
    CHECK(f.fdt.components[0].temperature.value != b.per_force[j].fdt.components[0].temperature.value);
  }
  CHECK(p2.energy_mean == doctest::Approx((a.energy_mean + b.energy_mean) / 2).epsilon(1e-12));

  // The file: the /results layout of an fdt output, the runs' table and the inputs recorded.
  const auto t = io::read_attribute(two.output, "/results/f0/" + p2.species[0], "T_dyn");
  CHECK(std::get<double>(t) == p2.per_force[0].fdt.components[0].temperature.value);
  CHECK(io::read_series(two.output, "f0_fdt_runs").samples() == 2);
  CHECK(io::read_series(two.output, "f1_fdt_trajectories").samples() == 4);
  const auto js = nlohmann::json::parse(std::ifstream(summary_path(two.output)));
  CHECK(js["subcommand"] == "pool");
  CHECK(js["parameters"]["input_1"] == dir.file("b.h5"));
  CHECK(js["parameters"]["input_1_seed"] == 12);
  CHECK(js["forces"][0]["species"][p2.species[0]].contains("run_scatter"));

  // A refit with another window: the run made with that window from the start, bit for bit.
  auto windowed = small_run(dir.file("w.h5"), 11);
  const double t_min = 0.6 * a.per_force[0].fdt.lag.back();
  windowed.analysis.window.t_min = t_min;
  const auto w = run_fdt(small_packing(), windowed, meta_of("fdt"));
  fdt_pool_parameters refit = one;
  refit.output = dir.file("refit.h5");
  refit.t_min = t_min;
  const auto pr = pool_fdt(refit, meta_of("pool"));
  for (std::size_t j = 0; j < w.per_force.size(); ++j) check_same(pr.per_force[j].fdt, w.per_force[j].fdt);
  CHECK(pr.per_force[0].fdt.components[0].temperature.value != p1.per_force[0].fdt.components[0].temperature.value);
}

TEST_CASE("pool_fdt: runs along x and z pool as they ran, axis by axis, and not with runs along x only") {
  scratch_dir dir;
  auto pa = small_run(dir.file("a.h5"), 11), pb = small_run(dir.file("b.h5"), 12);
  pa.axes = pb.axes = {0, 2};
  const auto a = run_fdt(small_packing(), pa, meta_of("fdt"));
  const auto b = run_fdt(small_packing(), pb, meta_of("fdt"));
  REQUIRE(a.per_force.front().fdt.components.size() == 3 * a.species.size());

  fdt_pool_parameters one;
  one.inputs = {dir.file("a.h5")};
  one.output = dir.file("one.h5");
  const auto p1 = pool_fdt(one, meta_of("pool"));
  for (std::size_t j = 0; j < a.per_force.size(); ++j) check_same(p1.per_force[j].fdt, a.per_force[j].fdt);
  fdt_pool_parameters two;
  two.inputs = {dir.file("a.h5"), dir.file("b.h5")};
  two.output = dir.file("two.h5");
  const auto p2 = pool_fdt(two, meta_of("pool"));
  REQUIRE(p2.per_force.front().runs.size() == 2);
  check_same(p2.per_force.front().runs[1], b.per_force.front().fdt);
  const auto js = nlohmann::json::parse(std::ifstream(summary_path(two.output)));
  CHECK(js["axes"] == "xz");
  CHECK(js["forces"][0]["isotropy"].contains(p2.species[0]));
  CHECK(js["forces"][0]["species_ratio_by_axis"].contains("z"));

  run_fdt(small_packing(), small_run(dir.file("x.h5"), 13), meta_of("fdt"));
  fdt_pool_parameters mixed;
  mixed.inputs = {dir.file("a.h5"), dir.file("x.h5")};
  mixed.output = dir.file("mixed.h5");
  std::string what;
  try {
    pool_fdt(mixed, meta_of("pool"));
  } catch (const std::invalid_argument& e) {
    what = e.what();
  }
  CHECK_MESSAGE(what.find("differ in axes (xz against x)") != std::string::npos, what);
}

TEST_CASE("pool_fdt refuses runs of another protocol, interrupted runs and repeated inputs") {
  scratch_dir dir;
  run_fdt(small_packing(), small_run(dir.file("a.h5"), 11), meta_of("fdt"));
  auto other = small_run(dir.file("c.h5"), 13);
  other.shear_rate = 2e-4;  // other forces pool (per force); another rate does not
  run_fdt(small_packing(), other, meta_of("fdt"));
  auto twice = small_run(dir.file("d.h5"), 15);
  twice.forces = {1.7e-5, 1.7e-5 * (1.0 + 1e-4)};  // two forces of the run, one force of a pool
  run_fdt(small_packing(), twice, meta_of("fdt"));
  auto stopped = small_run(dir.file("s.h5"), 14);
  stopped.control.stop_after_steps = 3000;
  REQUIRE(run_fdt(small_packing(), stopped, meta_of("fdt")).interrupted);

  const auto refuse = [&](std::vector<std::string> inputs, const std::string& output, const std::string& says) {
    fdt_pool_parameters p;
    p.inputs = std::move(inputs);
    p.output = output;
    std::string what;
    try {
      pool_fdt(p, meta_of("pool"));
    } catch (const std::invalid_argument& e) {
      what = e.what();
    }
    CHECK_MESSAGE(what.find(says) != std::string::npos, "expected '" << says << "' in: " << what);
    if (output != dir.file("a.h5")) CHECK_FALSE(std::filesystem::exists(output));
  };
  refuse({dir.file("a.h5"), dir.file("c.h5")}, dir.file("p.h5"), "differ in shear_rate");
  refuse({dir.file("a.h5"), dir.file("d.h5")}, dir.file("p.h5"), "force_0 = 1.7e-05 and force_1 = 1.70017e-05");
  refuse({dir.file("a.h5"), dir.file("s.h5")}, dir.file("p.h5"), "interrupted");
  refuse({dir.file("a.h5"), dir.file("a.h5")}, dir.file("p.h5"), "named twice");
  refuse({dir.file("a.h5")}, dir.file("a.h5"), "also an input");
  refuse({}, dir.file("p.h5"), "inputs");
}

TEST_CASE("pool_fdt: four runs or more are the jackknife groups, the trajectory grouping beside them") {
  scratch_dir dir;
  // Four runs of one trajectory each: grouping by run and by trajectory make the same groups, so
  // the headline must equal the trajectory analysis bit for bit (the plumbing of the groups); four
  // runs of two trajectories: the groups are the runs, the trajectory analysis another estimate.
  std::vector<std::string> single, pairs;
  std::vector<double> pressures;
  for (std::uint64_t k = 0; k < 4; ++k) {
    auto one = small_run(dir.file(fmt::format("s{}.h5", k)), 21 + k);
    one.trajectories = 1;
    run_fdt(small_packing(), one, meta_of("fdt"));
    single.push_back(one.output);
    const auto two = small_run(dir.file(fmt::format("p{}.h5", k)), 31 + k);
    pressures.push_back(run_fdt(small_packing(), two, meta_of("fdt")).pressure);
    pairs.push_back(two.output);
  }
  // Pools the inputs; every force's headline groups are the 4 runs, errors over them.
  const auto pooled = [&](const std::vector<std::string>& inputs, const std::string& output) {
    fdt_pool_parameters pp;
    pp.inputs = inputs;
    pp.output = dir.file(output);
    auto sum = pool_fdt(pp, meta_of("pool"));
    for (const auto& f : sum.per_force) {
      CHECK(f.groups_are_runs());
      REQUIRE(f.by_trajectory);
      CHECK(f.fdt.groups == 4);
      CHECK(f.fdt.error_over_groups);
    }
    return sum;
  };
  for (const auto& f : pooled(single, "single.h5").per_force) check_same(f.fdt, *f.by_trajectory);

  const auto p = pooled(pairs, "pairs.h5");
  for (const auto& f : p.per_force) {
    CHECK(f.by_trajectory->groups == 8);
    CHECK(f.fdt.realisations == 24);
    for (std::size_t c = 0; c < f.fdt.components.size(); ++c) {
      // The same rows, so the same estimate; another grouping, so another error.
      CHECK(f.fdt.components[c].temperature.value ==
            doctest::Approx(f.by_trajectory->components[c].temperature.value).epsilon(1e-12));
      CHECK(f.fdt.components[c].temperature.error != f.by_trajectory->components[c].temperature.error);
    }
  }
  // The background's errors over the runs too: the standard error of the runs' mean pressure.
  double mean = 0.0, ss = 0.0;
  for (const double v : pressures) mean += v / 4.0;
  for (const double v : pressures) ss += (v - mean) * (v - mean);
  CHECK(p.pressure == doctest::Approx(mean).epsilon(1e-12));
  CHECK(p.pressure_error == doctest::Approx(std::sqrt(ss / 3.0 / 4.0)).epsilon(1e-9));
  const auto js = nlohmann::json::parse(std::ifstream(summary_path(dir.file("pairs.h5"))));
  const auto& f0 = js["forces"][0];
  CHECK(f0["error_over"] == "runs");
  CHECK(f0["runs"] == 4);
  CHECK(f0["trajectories"] == 8);
  CHECK(f0["species"][p.species[0]]["t_dyn_error_runs"] == p.per_force[0].fdt.components[0].temperature.error);
  CHECK(f0["species"][p.species[0]]["t_dyn_error_trajectories"] ==
        p.per_force[0].by_trajectory->components[0].error_by_group);
  CHECK(f0.contains("species_ratio_by_trajectory"));
  CHECK(std::get<std::int64_t>(io::read_attribute(dir.file("pairs.h5"), "/results/f0", "error_over_runs")) == 1);
}

TEST_CASE("pool_fdt: runs with different forces pool per force, each over the runs that ran it, under their own index") {
  scratch_dir dir;
  // Forces a and b; the runs {a}, {a, b}, {b, a} (b first: its series f0_ are b's), {b}, {b}.
  // So a is pooled over 3 runs (by trajectory) and b over 4 (by run) that are not the first 4
  // inputs. Every per-run analysis must be that run's own at the force (read under the run's own
  // index: reading the pool's index would give run 2 its b at a, and run 3 no series at b).
  const double fa = 1.7e-5, fb = 2.6e-5;
  const std::vector<std::vector<double>> sets{{fa}, {fa, fb}, {fb, fa}, {fb}, {fb}};
  std::vector<std::string> files;
  std::vector<fdt_summary> alone;
  for (std::size_t r = 0; r < sets.size(); ++r) {
    auto p = small_run(dir.file(fmt::format("r{}.h5", r)), 40 + r);
    p.forces = sets[r];
    alone.push_back(run_fdt(small_packing(), p, meta_of("fdt")));
    files.push_back(p.output);
  }
  // The run's own analysis at force f (its index of f in its own order).
  const auto own = [&](std::size_t r, double f) -> const fdt_result& {
    for (const auto& fr : alone[r].per_force)
      if (fr.force == f) return fr.fdt;
    FAIL("run ", r, " has no force ", f);
    return alone[r].per_force.front().fdt;
  };
  const auto pooled = [&](const std::vector<std::size_t>& which, const std::string& output) {
    fdt_pool_parameters pp;
    for (const auto r : which) pp.inputs.push_back(files[r]);
    pp.output = dir.file(output);
    return pool_fdt(pp, meta_of("pool"));
  };

  const auto p = pooled({0, 1, 2, 3, 4}, "p.h5");
  REQUIRE(p.per_force.size() == 2);
  CHECK(p.runs == 5);
  CHECK(p.trajectories == 10);
  const auto& a = p.per_force[0];  // the first input's force first
  const auto& b = p.per_force[1];
  CHECK(a.force == fa);
  CHECK(b.force == fb);
  CHECK(a.pooled_runs == 3);
  CHECK(b.pooled_runs == 4);
  CHECK_FALSE(a.groups_are_runs());  // 3 runs: errors over their 6 trajectories
  CHECK(a.fdt.groups == 6);
  CHECK(a.fdt.realisations == 18);
  CHECK(a.trajectories.size() == 6);
  REQUIRE(b.groups_are_runs());  // 4 runs, numbered 0-3 though they are inputs 1-4
  CHECK(b.fdt.groups == 4);
  CHECK(b.by_trajectory->groups == 8);
  CHECK(b.fdt.realisations == 24);
  REQUIRE(a.runs.size() == 3);
  REQUIRE(b.runs.size() == 4);
  for (std::size_t k = 0; k < 3; ++k) check_same(a.runs[k], own(k, fa));
  for (std::size_t k = 0; k < 4; ++k) check_same(b.runs[k], own(k + 1, fb));

  // b's pool is the pool of the four runs that have it: run 0 (a alone) adds nothing to it.
  const auto q = pooled({1, 2, 3, 4}, "q.h5");
  REQUIRE(q.per_force.size() == 2);
  check_same(q.per_force[1].fdt, b.fdt);
  check_same(*q.per_force[1].by_trajectory, *b.by_trajectory);
  // Another input order, another order of the pool's forces (b first: run 2's own order), the
  // same rows at each force: the same estimates (to rounding: the rows come in another order).
  const auto o = pooled({2, 1, 0, 3, 4}, "o.h5");
  REQUIRE(o.per_force.size() == 2);
  CHECK(o.per_force[0].force == fb);
  CHECK(o.per_force[1].force == fa);
  for (const auto& [x, y] : {std::pair{&o.per_force[1], &a}, std::pair{&o.per_force[0], &b}}) {
    CHECK(x->pooled_runs == y->pooled_runs);
    CHECK(x->fdt.realisations == y->fdt.realisations);
    for (std::size_t c = 0; c < y->fdt.components.size(); ++c) {
      CHECK(x->fdt.components[c].temperature.value ==
            doctest::Approx(y->fdt.components[c].temperature.value).epsilon(1e-9));
      CHECK(x->fdt.components[c].temperature.error ==
            doctest::Approx(y->fdt.components[c].temperature.error).epsilon(1e-9));
    }
  }

  // The counts per force, in the file and in summary.json.
  const auto attr = [&](const std::string& object, const std::string& name) {
    return std::get<std::int64_t>(io::read_attribute(dir.file("p.h5"), object, name));
  };
  CHECK(attr("/results/f0", "runs") == 3);
  CHECK(attr("/results/f0", "trajectories") == 6);
  CHECK(attr("/results/f0", "error_over_trajectories") == 1);
  CHECK(attr("/results/f1", "runs") == 4);
  CHECK(attr("/results/f1", "trajectories") == 8);
  CHECK(attr("/results/f1", "error_over_runs") == 1);
  CHECK(attr("/results", "inputs") == 5);
  CHECK(io::read_series(dir.file("p.h5"), "f0_fdt_runs").samples() == 3);
  CHECK(io::read_series(dir.file("p.h5"), "f1_fdt_runs").samples() == 4);
  const auto js = nlohmann::json::parse(std::ifstream(summary_path(dir.file("p.h5"))));
  CHECK(js["parameters"]["inputs"] == 5);
  CHECK(js["forces"][0]["runs"] == 3);
  CHECK(js["forces"][0]["trajectories"] == 6);
  CHECK(js["forces"][0]["error_over"] == "trajectories");
  CHECK(js["forces"][1]["runs"] == 4);
  CHECK(js["forces"][1]["trajectories"] == 8);
  CHECK(js["forces"][1]["error_over"] == "runs");
  CHECK(js["forces"][0]["species"][p.species[0]]["run_scatter"]["count"] == 3);
  const auto text = format_summary(p);
  CHECK_MESSAGE(text.find("errors over 6 trajectories of 3 runs") != std::string::npos, text);
  CHECK_MESSAGE(text.find("errors over 4 runs") != std::string::npos, text);
  CHECK_MESSAGE(text.find("f = 1.7e-05 3 runs (6 trajectories), f = 2.6e-05 4 runs (8 trajectories)") != std::string::npos,
                text);

  // A force of a single run pools too: that run's own numbers.
  const auto one = pooled({0, 3}, "one.h5");
  REQUIRE(one.per_force.size() == 2);
  CHECK(one.per_force[0].pooled_runs == 1);
  CHECK(one.per_force[0].runs.empty());
  check_same(one.per_force[0].fdt, own(0, fa));
  check_same(one.per_force[1].fdt, own(3, fb));
}
