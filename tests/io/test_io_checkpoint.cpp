// Checkpoints: bit-exact round trip of everything a restart needs, refusal of other format
// versions, consistency checks of the saved neighbour list, and atomic replacement.
#include <doctest/doctest.h>

#include <filesystem>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/snapshot.hpp"
#include "io_test_support.hpp"

using namespace edwards;
using namespace edwards::io;

namespace {

checkpoint sample_checkpoint(std::uint64_t seed, bool friction) {
  double L = 0;
  checkpoint c;
  c.state = test::random_state(50, seed, L);
  const counter_rng rng(seed);
  for (Eigen::Index i = 0; i < c.state.n(); ++i) {
    const auto z = rng.normal4(1, static_cast<std::uint64_t>(i), 9);
    c.state.f.col(i) = vec3(z.z[0], z.z[1], z.z[2]);
    c.state.torque.col(i) = vec3(z.z[3], -z.z[0], 1e-300 * z.z[1]);  // subnormal-adjacent values too
  }
  c.box = lees_edwards_box(L, 3e-4, 12.345);
  c.step = 987654321;
  c.time = 1234.5678;
  c.dt = 0.0137;
  neighbor_list list(0.6);  // skin wide enough for a non-empty list on this lattice
  list.build(c.state.x, c.state.radius, c.box);
  c.neighbors = list.save();
  REQUIRE(c.neighbors.neighbors.size() > 0);
  if (friction) {
    c.contact_history.resize(static_cast<Eigen::Index>(list.pair_count()), 3);
    for (Eigen::Index k = 0; k < c.contact_history.rows(); ++k) {
      const auto z = rng.normal4(2, static_cast<std::uint64_t>(k), 9);
      c.contact_history.row(k) = Eigen::RowVector3d(z.z[0], z.z[1], z.z[2]) * 1e-3;
    }
  }
  c.seed = 0xffffffffffffffffULL;
  c.rng_counters = {{"langevin", 42}, {"response_signs", 1ULL << 63}};
  Eigen::MatrixXd acc(3, 4);
  acc << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0.1;
  c.blobs = {{"msd_accumulator", acc}, {"scheduler_position", Eigen::MatrixXd::Constant(1, 1, 7.0)},
             {"empty", Eigen::MatrixXd(0, 2)}};
  c.strings = {{"stage", "anneal T*=1e-5"}, {"protocol", "shear"}};
  c.meta.creation_time = "2026-05-06T07:08:09Z";
  c.meta.author = "tester";
  c.meta.set("rate", 1e-4);
  return c;
}

// Same shape and the same values (Eigen's == requires equal shapes; an empty matrix may be
// 0 x 0 or 0 x 3, and both mean "no rows").
bool same_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.size() == 0 && b.size() == 0) return a.rows() == b.rows();
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

void check_same(const checkpoint& a, const checkpoint& b) {
  CHECK(a.format_version == b.format_version);
  CHECK(a.code_version == b.code_version);
  CHECK(a.state.x == b.state.x);
  CHECK(a.state.v == b.state.v);
  CHECK(a.state.w == b.state.w);
  CHECK(a.state.f == b.state.f);
  CHECK(a.state.torque == b.state.torque);
  CHECK(a.state.image == b.state.image);
  CHECK(a.state.id == b.state.id);
  CHECK(a.state.type == b.state.type);
  CHECK((a.state.radius == b.state.radius).all());
  CHECK((a.state.inertia == b.state.inertia).all());
  CHECK(a.box.length() == b.box.length());
  CHECK(a.box.shear_rate() == b.box.shear_rate());
  CHECK(a.box.strain() == b.box.strain());
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK(a.dt == b.dt);
  CHECK(a.neighbors.skin == b.neighbors.skin);
  CHECK(a.neighbors.row_start == b.neighbors.row_start);
  CHECK(a.neighbors.neighbors == b.neighbors.neighbors);
  CHECK(a.neighbors.positions_at_build == b.neighbors.positions_at_build);
  CHECK(a.neighbors.strain_at_build == b.neighbors.strain_at_build);
  CHECK(a.neighbors.length_at_build == b.neighbors.length_at_build);
  CHECK(a.neighbors.reach_at_build == b.neighbors.reach_at_build);
  CHECK(a.neighbors.builds == b.neighbors.builds);
  CHECK(a.contact_history.rows() == b.contact_history.rows());
  CHECK(same_matrix(a.contact_history, b.contact_history));
  CHECK(a.seed == b.seed);
  CHECK(a.rng_counters == b.rng_counters);
  CHECK(a.blobs.size() == b.blobs.size());
  for (const auto& [k, m] : a.blobs) {
    REQUIRE(b.blobs.contains(k));
    CHECK(b.blobs.at(k).rows() == m.rows());
    CHECK(b.blobs.at(k).cols() == m.cols());
    CHECK(same_matrix(b.blobs.at(k), m));
  }
  CHECK(a.strings == b.strings);
  CHECK(a.meta == b.meta);
}

}  // namespace

TEST_CASE("checkpoint round trip is bit-exact, with and without contact histories") {
  test::scratch_dir dir;
  for (const bool friction : {true, false}) {
    CAPTURE(friction);
    const checkpoint c = sample_checkpoint(21, friction);
    write_checkpoint(dir.file("c.h5"), c);
    const checkpoint back = read_checkpoint(dir.file("c.h5"));
    check_same(c, back);
    if (!friction) CHECK(back.contact_history.rows() == 0);
    // The list restores into a neighbor_list that saves the same state again.
    neighbor_list list;
    list.restore(back.neighbors);
    CHECK(list.save().neighbors == c.neighbors.neighbors);
    CHECK_FALSE(list.needs_rebuild(back.state.x, back.box));
    // read_packing recognises a checkpoint.
    CHECK(read_packing(dir.file("c.h5")).state.x == c.state.x);
  }
}

TEST_CASE("a checkpoint of another format version is refused by name") {
  test::scratch_dir dir;
  checkpoint c = sample_checkpoint(3, true);
  c.format_version = 2;
  write_checkpoint(dir.file("v2.h5"), c);
  try {
    (void)read_checkpoint(dir.file("v2.h5"));
    FAIL("version 2 accepted");
  } catch (const io_error& e) {
    CHECK(e.field() == "/@checkpoint_format_version");
    CHECK(std::string(e.what()).find("format version 2") != std::string::npos);
    CHECK(std::string(e.what()).find("format version 1 only") != std::string::npos);
  }
  // A snapshot is not a checkpoint.
  write_snapshot(dir.file("snap.h5"), c.state, c.box, 0, 0.0, c.meta);
  CHECK_THROWS_WITH_AS((void)read_checkpoint(dir.file("snap.h5")), doctest::Contains("not an edwards checkpoint"), io_error);
}

TEST_CASE("atomic checkpoint replacement: the previous checkpoint survives a writer killed mid-way") {
  test::scratch_dir dir;
  const std::string path = dir.file("run.ckpt");
  const checkpoint first = sample_checkpoint(5, true);
  write_checkpoint(path, first);
  // A writer killed before its rename leaves only a partial .tmp behind.
  std::filesystem::copy_file(path, path + ".tmp");
  std::filesystem::resize_file(path + ".tmp", std::filesystem::file_size(path) / 2);
  check_same(first, read_checkpoint(path));
  CHECK_THROWS_AS((void)read_checkpoint(path + ".tmp"), io_error);
  // The next write replaces both.
  checkpoint second = sample_checkpoint(6, true);
  second.step = first.step + 1000;
  write_checkpoint(path, second);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
  CHECK(read_checkpoint(path).step == second.step);
}

TEST_CASE("write_checkpoint refuses names it cannot store and histories of the wrong width") {
  test::scratch_dir dir;
  checkpoint c = sample_checkpoint(8, true);
  c.blobs["a/b"] = Eigen::MatrixXd::Zero(1, 1);
  CHECK_THROWS_AS(write_checkpoint(dir.file("x.h5"), c), std::invalid_argument);
  c = sample_checkpoint(8, true);
  c.contact_history = Eigen::MatrixXd::Zero(4, 2);
  CHECK_THROWS_AS(write_checkpoint(dir.file("x.h5"), c), std::invalid_argument);
}
