// Exact restart of the anneal experiment: a run stopped inside every phase (the equilibration at
// A and its last step, A -> B, the end of path 1, a path's quench, route 2, the replica) and
// continued each time from its checkpoint in fresh objects ends bit-identical to the
// uninterrupted run: every dataset of the output file, every array of the final checkpoint (all
// samplers, series, position) and the summary (T_Edw, every path's energies and reports). The
// output published at each stop is readable, marked interrupted, and holds the finished paths
// exactly. A restart with other parameters, or of another protocol, is refused by name.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>

#include "anneal_support.hpp"
#include "edwards/io/checkpoint.hpp"
#include "edwards/protocols/shear.hpp"
#include "reliability_support.hpp"

using namespace edwards;

namespace {

using test::same_bits;


void check_same_report(const blocked_state_report& a, const blocked_state_report& b) {
  CHECK(same_bits(a.energy, b.energy));
  CHECK(same_bits(a.e_block, b.e_block));
  CHECK(same_bits(a.max_force_ratio, b.max_force_ratio));
  CHECK(same_bits(a.mean_contact_force, b.mean_contact_force));
  CHECK(same_bits(a.unbalanced_fraction, b.unbalanced_fraction));
  CHECK(same_bits(a.mean_coordination, b.mean_coordination));
  CHECK(a.contacts == b.contacts);
  CHECK(a.rattlers == b.rattlers);
}

void check_same_summary(const anneal_summary& a, const anneal_summary& b) {
  CHECK(a.steps_total == b.steps_total);
  CHECK(a.clamped_steps == b.clamped_steps);
  CHECK(same_bits(a.energy_a_first_half.value, b.energy_a_first_half.value));
  CHECK(same_bits(a.energy_a_second_half.error, b.energy_a_second_half.error));
  CHECK(same_bits(a.e_block_equipartition_a, b.e_block_equipartition_a));
  check_same_report(a.at_a, b.at_a);
  check_same_report(a.at_b, b.at_b);
  REQUIRE(a.paths.size() == b.paths.size());
  for (std::size_t k = 0; k < a.paths.size(); ++k) {
    CAPTURE(a.paths[k].name);
    CHECK(a.paths[k].name == b.paths[k].name);
    CHECK(a.paths[k].frame == b.paths[k].frame);
    CHECK(same_bits(a.paths[k].t_star_end, b.paths[k].t_star_end));
    CHECK(same_bits(a.paths[k].energy_before_quench, b.paths[k].energy_before_quench));
    CHECK(same_bits(a.paths[k].z_score, b.paths[k].z_score));
    check_same_report(a.paths[k].report, b.paths[k].report);
  }
  CHECK(a.t_edw.found == b.t_edw.found);
  CHECK(a.t_edw.note == b.t_edw.note);
  CHECK(a.t_edw.used == b.t_edw.used);
  CHECK(same_bits(a.t_edw.t_edw.value, b.t_edw.t_edw.value));
  CHECK(same_bits(a.t_edw.t_edw.error, b.t_edw.t_edw.error));
  CHECK(same_bits(a.t_edw.ratio.value, b.t_edw.ratio.value));
  CHECK(same_bits(a.t_edw_before_quench.t_edw.value, b.t_edw_before_quench.t_edw.value));
  CHECK(same_bits(a.endpoint_scatter, b.endpoint_scatter));
  CHECK(same_bits(a.replica_spread, b.replica_spread));
  CHECK(a.has_route2 == b.has_route2);
  CHECK(same_bits(a.path_independence.z, b.path_independence.z));
}

void check_same_files(const std::string& a, const std::string& b) {
  const auto diff = test::differing_datasets(a, b);
  for (const auto& d : diff) MESSAGE("differs: " << d);
  CHECK(diff.empty());
  CHECK(test::datasets(a).size() > 10);
}

void check_same_blobs(const io::checkpoint& a, const io::checkpoint& b) {
  CHECK(a.state.x == b.state.x);
  CHECK(a.state.v == b.state.v);
  CHECK(a.blobs.size() == b.blobs.size());
  for (const auto& [k, m] : a.blobs) {
    CAPTURE(k);
    REQUIRE(b.blobs.contains(k));
    CHECK(same_bits(b.blobs.at(k), m));
  }
}

// Stages: 600 + 600 on the trunk; 5 paths from B (paths 1-3, 2 scan endpoints) of 1200 + 600;
// route 2 (1800 + 600) and the replica (600 + 1200 + 600).
const test::anneal_stage_steps stage_steps{600, 600, 1200, 600};
constexpr std::uint64_t total_steps = 2 * 600 + 5 * 1800 + 2 * 2400;  // 15000

}  // namespace

TEST_CASE("anneal: stopped inside every phase and restarted in fresh objects, the run ends bit-identical") {
  test::scratch_dir dir;
  const auto& start = test::anneal_packing();
  const auto ref = test::anneal_reference();
  io::run_metadata meta;
  meta.command_line = "test_restart_anneal";
  auto p = test::anneal_protocol(stage_steps);
  p.output = dir.file("a.h5");
  const auto whole = run_anneal(start, ref, p, meta);
  REQUIRE_FALSE(whole.interrupted);
  REQUIRE(whole.paths.size() == 7);
  CHECK(whole.steps_total == total_steps);
  CHECK(whole.paths.back().name == "path1_replica");
  CHECK_FALSE(std::filesystem::exists(dir.file("a.h5.part")));

  // Inside the equilibration; at its last step; inside A -> B (1200 is B); at the last step of
  // path 1 (3000); inside path 2's quench (4500); inside route 2 (10200 to 12600: 11500) and
  // inside the replica (12600 to 15000: 13900, its T_aux stage).
  const std::vector<std::uint64_t> stops = {250, 600, 900, 3000, 4500, 11500, 13900};
  const std::vector<int> finished = {0, 0, 0, 1, 1, 5, 6};  // paths finished at each stop
  p.output = dir.file("b.h5");
  p.control.checkpoint_steps = 333;  // extra checkpoints on the way change nothing
  std::uint64_t at = 0;
  for (std::size_t k = 0; k < stops.size(); ++k) {
    CAPTURE(stops[k]);
    p.control.stop_after_steps = stops[k] - at;
    const auto part = k == 0 ? run_anneal(start, ref, p, meta) : resume_anneal(dir.file("b.ckpt.h5"), ref, p, meta);
    at = stops[k];
    CHECK(part.interrupted);
    CHECK(part.steps_total == stops[k]);
    // What a stop leaves: a closed, published output with the paths finished so far, exactly.
    CHECK_FALSE(std::filesystem::exists(dir.file("b.h5.part")));
    CHECK(std::get<std::int64_t>(io::read_attribute(p.output, "/results", "interrupted")) == 1);
    REQUIRE(part.paths.size() == static_cast<std::size_t>(finished[k]));
    CHECK(io::snapshot_frames(p.output) == 1 + (stops[k] >= 600 ? 1 : 0) + (stops[k] >= 1200 ? 1 : 0) + finished[k]);
    for (const auto& r : part.paths) {
      CAPTURE(r.name);
      const auto& w = whole.paths[static_cast<std::size_t>(r.frame - 3)];
      CHECK(w.name == r.name);
      CHECK(same_bits(std::get<double>(io::read_attribute(p.output, "/results/paths/" + r.name, "E")), w.report.energy));
      CHECK(io::read_snapshot(p.output, r.frame).state.x == io::read_snapshot(dir.file("a.h5"), w.frame).state.x);
    }
    CHECK(io::read_checkpoint(dir.file("b.ckpt.h5")).strings.at("protocol") == "anneal");
  }
  p.control.stop_after_steps = 0;
  const auto resumed = resume_anneal(dir.file("b.ckpt.h5"), ref, p, meta);
  CHECK_FALSE(resumed.interrupted);
  const auto m = io::read_packing(p.output).meta;
  REQUIRE(m.find("restarts") != nullptr);
  CHECK(std::get<std::int64_t>(*m.find("restarts")) == 7);  // one per resume above

  check_same_files(dir.file("a.h5"), dir.file("b.h5"));
  check_same_summary(whole, resumed);
  check_same_blobs(io::read_checkpoint(dir.file("a.ckpt.h5")), io::read_checkpoint(dir.file("b.ckpt.h5")));
  CHECK(std::get<double>(io::read_attribute(dir.file("b.h5"), "/results/T_Edw", "T_Edw")) == whole.t_edw.t_edw.value);

  // Restarting from the final checkpoint takes no step and rewrites the same file.
  p.output = dir.file("c.h5");
  std::filesystem::copy_file(dir.file("b.h5"), dir.file("c.h5"));
  p.checkpoint = dir.file("b.ckpt.h5");
  const auto again = resume_anneal(dir.file("b.ckpt.h5"), ref, p, meta);
  CHECK(again.steps_total == total_steps);
  check_same_summary(whole, again);
  check_same_files(dir.file("a.h5"), dir.file("c.h5"));
}

TEST_CASE("anneal: a restart with other parameters, or of another protocol, is refused by name") {
  test::scratch_dir dir;
  const auto& start = test::anneal_packing();
  const auto ref = test::anneal_reference();
  auto p = test::anneal_protocol(stage_steps);
  p.output = dir.file("a.h5");
  p.control.stop_after_steps = 700;
  REQUIRE(run_anneal(start, ref, p, {}).interrupted);
  const auto ckpt = dir.file("a.ckpt.h5");
  const auto refused = [&](const anneal_parameters& q, const std::string& what) {
    CAPTURE(what);
    CHECK_THROWS_WITH_AS(resume_anneal(ckpt, ref, q, {}), doctest::Contains(what.c_str()), std::invalid_argument);
  };
  auto q = p;
  q.t_star_b = 2.0 * p.t_star_b;
  refused(q, fmt::format("parameter t_star_b (--t-star-b) = {} differs from the checkpoint's {}", q.t_star_b, p.t_star_b));
  q = p;
  q.seed = 9;
  refused(q, "seed (--seed) = 9");
  q = p;
  q.scan_points = 4;
  refused(q, "scan_points (--scan-points) = 4");
  q = p;
  q.path_order = "together";
  refused(q, "path_order (--path-order) = together");
  q = p;
  q.t_dyn = 0.0;  // then the reference's T_dyn, which this reference does not have
  CHECK_THROWS_WITH_AS(resume_anneal(ckpt, ref, q, {}), doctest::Contains("t_dyn = 0"), std::invalid_argument);
  q = p;
  q.t_dyn = 1.5 * p.t_dyn;
  refused(q, "t_dyn (--t-dyn, or the T_dyn of --reference)");
  // The cadence, the stop and the output may change.
  q = p;
  q.control.checkpoint_steps = 100;
  q.control.stop_after_steps = 10;
  CHECK(resume_anneal(ckpt, ref, q, {}).interrupted);

  // Checkpoints of other protocols, both ways.
  shear_parameters s;
  s.steps = 20;
  s.output = dir.file("s.h5");
  s.control.progress_seconds = 0.0;
  run_shear(start, s, {});
  CHECK_THROWS_WITH_AS(resume_anneal(dir.file("s.ckpt.h5"), ref, p, {}), doctest::Contains("protocol = 'shear'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(resume_shear(ckpt, s, {}), doctest::Contains("protocol = 'anneal'"), std::invalid_argument);
}

TEST_CASE("anneal: checkpoints by wall time change nothing") {
  test::scratch_dir dir;
  const auto ref = test::anneal_reference();
  auto p = test::anneal_protocol({300, 300, 600, 300});
  p.output = dir.file("a.h5");
  const auto a = run_anneal(test::anneal_packing(), ref, p, {});
  p.output = dir.file("b.h5");
  p.control.checkpoint_seconds = 1e-3;  // every 256 steps, the cadence's finest grain
  const auto b = run_anneal(test::anneal_packing(), ref, p, {});
  check_same_files(dir.file("a.h5"), dir.file("b.h5"));
  check_same_summary(a, b);
}

TEST_CASE("anneal: a numerical failure names the grain and leaves the last good checkpoint and a readable output") {
  test::scratch_dir dir;
  auto p = test::anneal_protocol(stage_steps);
  p.dt = 2.0;  // 10 times the default, without the curvature clamp: the grains run into each other
  p.dt_safety = 0.0;
  p.control.checkpoint_steps = 100;
  p.output = dir.file("a.h5");
  CHECK_THROWS_WITH_AS(run_anneal(test::anneal_packing(), test::anneal_reference(), p, {}),
                       doctest::Contains("anneal: numerical failure at step"), numerical_failure);
  try {
    run_anneal(test::anneal_packing(), test::anneal_reference(), p, {});
  } catch (const numerical_failure& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find("grain id") != std::string::npos);
    CHECK(what.find("the last good checkpoint is " + dir.file("a.ckpt.h5")) != std::string::npos);
  }
  CHECK_NOTHROW(io::read_checkpoint(dir.file("a.ckpt.h5")));
  CHECK(io::snapshot_frames(dir.file("a.h5")) >= 1);
  CHECK_NOTHROW(io::read_series(dir.file("a.h5")));
}
