// Every refusal path of the readers: each bad input must raise io_error whose field() names the
// offending field (and whose message says what was found and what is accepted), never a crash
// and never a silently wrong packing.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "h5.hpp"
#include "io_test_support.hpp"

using namespace edwards;
using namespace edwards::io;

namespace {

// Runs `read` and checks that it throws io_error with the given field (exactly) and that the
// message contains `needle`.
void expect_refusal(const std::function<void()>& read, const std::string& field, const std::string& needle) {
  CAPTURE(field);
  try {
    read();
    FAIL("accepted a bad input");
  } catch (const io_error& e) {
    const std::string message = e.what();
    CAPTURE(message);
    CHECK(e.field() == field);
    CHECK(std::string(e.what()).find(needle) != std::string::npos);
  }
}

// ---- LAMMPS text -------------------------------------------------------------------------

// Three well-separated grains in a cube of side 10, types 1 and 2.
std::string lammps_text(const std::string& header_extra = "", const std::string& atoms = "",
                        const std::string& sections = "", const std::string& bounds = "") {
  return "title line\n\n3 atoms\n2 atom types\n" + header_extra +
         (bounds.empty() ? "0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n0 0 2.5 xy xz yz\n" : bounds) + sections +
         "\nAtoms # sphere\n\n" +
         (atoms.empty() ? "1 1 2 1 1 1 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n" : atoms);
}

loaded_packing parse(const std::string& text, const validation_options& opt = {}) {
  std::istringstream in(text);
  return parse_lammps_data(in, "bad.data", 1.0, opt);
}

// ---- HDF5 ---------------------------------------------------------------------------------

struct snapshot_fixture {
  test::scratch_dir dir;
  double L = 0;
  particle_state s;
  std::string path;
  snapshot_fixture() : s(test::random_state(8, 17, L)), path(dir.file("bad.h5")) {}

  // Writes a valid snapshot, then lets `mutate` damage it through the HDF5 API.
  std::string make(const std::function<void(hid_t)>& mutate) {
    write_snapshot(path, s, lees_edwards_box(L, 0.0, 0.1), 10, 1.0, run_metadata{});
    h5::handle f = h5::open_file(path, true);
    mutate(f);
    return path;
  }
  // Rewrites /particles/all/<element>/value with one entry changed.
  void poke_frame(hid_t f, const std::string& element, Eigen::Index grain, int k, double value) {
    const std::string p = "/particles/all/" + element + "/value";
    coords x(3, s.n());
    h5::handle d = h5::open_dataset(f, p);
    h5::read_rows(d, H5T_NATIVE_DOUBLE, x.data(), 0, static_cast<hsize_t>(-1));
    d.reset();
    x(k, grain) = value;
    h5::write_dataset(f, p, x.data(), {1, static_cast<hsize_t>(s.n()), 3});
  }
};

}  // namespace

TEST_CASE("the LAMMPS base text is valid (so each refusal below is caused by its one change)") {
  const auto p = parse(lammps_text());
  CHECK(p.state.size() == 3);
  CHECK(p.box.offset() == doctest::Approx(2.5));
}

TEST_CASE("LAMMPS data: each bad input is refused naming its field") {
  const auto refuse = [](const std::string& text, const std::string& field, const std::string& needle) {
    expect_refusal([&] { (void)parse(text); }, field, needle);
  };
  SUBCASE("a tilt other than yz") {
    refuse(lammps_text("", "", "", "0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n0.5 0 0 xy xz yz\n"), "xy xz yz",
           "only yz");
  }
  SUBCASE("a yz tilt beyond LAMMPS's L/2") {
    refuse(lammps_text("", "", "", "0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n0 0 7.5 xy xz yz\n"), "xy xz yz",
           "|yz| <= L/2");
  }
  SUBCASE("a Masses section") { refuse(lammps_text("", "", "\nMasses\n\n1 1\n2 1\n"), "Masses", "no sense"); }
  SUBCASE("a Bonds section") { refuse(lammps_text("", "", "\nBonds\n\n1 1 1 2\n"), "Bonds", "no sense"); }
  SUBCASE("bonds declared in the header") { refuse(lammps_text("4 bonds\n"), "bonds", "accepted: 0"); }
  SUBCASE("an unknown section") { refuse(lammps_text("", "", "\nFrobnicate\n\n1 2\n"), "Frobnicate", "unknown section"); }
  SUBCASE("an unrecognised header line") { refuse(lammps_text("7 widgets\n"), "header", "unrecognised"); }
  SUBCASE("duplicate atom ids") {
    refuse(lammps_text("", "1 1 2 1 1 1 1\n2 2 1.5 1 5 5 5\n2 1 2 1 8 2 5\n"), "Atoms", "appears twice");
  }
  SUBCASE("missing atoms") { refuse(lammps_text("", "1 1 2 1 1 1 1\n2 2 1.5 1 5 5 5\n"), "Atoms", "2 lines found"); }
  SUBCASE("missing atoms, next section reached") {
    refuse(lammps_text("", "1 1 2 1 1 1 1\n\nVelocities\n\n1 0 0 0 0 0 0\n"), "Atoms", "1 lines found");
  }
  SUBCASE("a box that is not cubic") {
    refuse(lammps_text("", "", "", "0 10 xlo xhi\n0 10 ylo yhi\n0 11 zlo zhi\n"), "zlo zhi", "not cubic");
  }
  SUBCASE("a missing box bound") { refuse(lammps_text("", "", "", "0 10 xlo xhi\n0 10 ylo yhi\n"), "zlo zhi", "missing"); }
  SUBCASE("an inverted box bound") {
    refuse(lammps_text("", "", "", "10 0 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n"), "xlo xhi", "lo < hi");
  }
  SUBCASE("a negative diameter") {
    refuse(lammps_text("", "1 1 -2 1 1 1 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "diameter -2");
  }
  SUBCASE("a zero density") {
    refuse(lammps_text("", "1 1 2 0 1 1 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "density 0");
  }
  SUBCASE("a NaN position") {
    refuse(lammps_text("", "1 1 2 1 nan 1 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "outside the box");
  }
  SUBCASE("a grain outside the box") {
    refuse(lammps_text("", "1 1 2 1 1 1 10.5\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "outside the box");
  }
  SUBCASE("a type beyond the declared atom types") {
    refuse(lammps_text("", "1 3 2 1 1 1 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "type 3");
  }
  SUBCASE("a token that is not a number") {
    refuse(lammps_text("", "1 1 2 1 1 one 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "'one' is not a number");
  }
  SUBCASE("a wrong column count") {
    refuse(lammps_text("", "1 1 2 1 1 1 1 0\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n"), "Atoms", "8 columns");
  }
  SUBCASE("another atom style") {
    std::string t = lammps_text();
    t.replace(t.find("# sphere"), 8, "# atomic");
    refuse(t, "Atoms", "atom style 'atomic'");
  }
  SUBCASE("one diameter with two densities") {
    refuse(lammps_text("", "1 1 2 1 1 1 1\n2 2 1.5 1 5 5 5\n3 2 2 3 8 2 5\n"), "Atoms", "one density per diameter");
  }
  SUBCASE("Velocities naming an unknown atom") {
    refuse(lammps_text() + "\nVelocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n9 0 0 0 0 0 0\n", "Velocities",
           "id 9 is not in the Atoms section");
  }
  SUBCASE("Velocities with a repeated atom") {
    refuse(lammps_text() + "\nVelocities\n\n1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n", "Velocities",
           "appears twice");
  }
  SUBCASE("a section given twice") {
    refuse(lammps_text() + "\nAtoms # sphere\n\n1 1 2 1 1 1 1\n2 2 1.5 1 5 5 5\n3 1 2 1 8 2 5\n", "Atoms",
           "appears twice");
  }
  SUBCASE("overlapping grains beyond the bound") {
    // Radii 1 and 0.75 at distance 1.1: overlap 0.65 = 0.87 x the smaller radius > 0.5.
    const std::string t = lammps_text("", "1 1 2 1 1 1 1\n2 2 1.5 1 2.1 1 1\n3 1 2 1 8 2 5\n");
    refuse(t, "overlap", "accepted: at most 0.5");
    validation_options loose;
    loose.max_overlap_fraction = 0.9;
    CHECK(parse(t, loose).state.size() == 3);  // the bound is a parameter
  }
  SUBCASE("an empty file") { refuse("", "file", "empty"); }
}

TEST_CASE("LAMMPS data: a file that does not exist") {
  expect_refusal([] { (void)read_lammps_data("/nonexistent/dir/p.data"); }, "file", "cannot open");
}

TEST_CASE("H5MD snapshot: each damaged field is refused by name") {
  snapshot_fixture fx;
  const auto refuse = [&](const std::function<void(hid_t)>& mutate, const std::string& field, const std::string& needle) {
    const std::string p = fx.make(mutate);
    expect_refusal([&] { (void)read_snapshot(p); }, field, needle);
  };
  const auto n = static_cast<hsize_t>(fx.s.n());
  SUBCASE("the unmodified file reads") { CHECK(read_snapshot(fx.make([](hid_t) {})).state.x == fx.s.x); }
  SUBCASE("missing dataset") {
    refuse([](hid_t f) { h5::remove_if_exists(f, "/particles/all/id"); }, "/particles/all/id", "missing dataset");
  }
  SUBCASE("missing group") {
    refuse([](hid_t f) { h5::remove_if_exists(f, "/parameters/species"); }, "/parameters/species", "missing group");
  }
  SUBCASE("missing /particles") {
    refuse([](hid_t f) { h5::remove_if_exists(f, "/particles"); }, "/particles", "missing group");
  }
  SUBCASE("wrong shape") {
    refuse([&](hid_t f) {
      std::vector<double> r(n - 1, 1.0);
      h5::write_dataset(f, "/particles/all/radius", r.data(), {n - 1});
    }, "/particles/all/radius", "does not match the accepted [8]");
  }
  SUBCASE("a string where numbers belong") {
    refuse([&](hid_t f) { h5::write_strings(f, "/particles/all/mass", std::vector<std::string>(n, "heavy")); },
           "/particles/all/mass", "not a numeric type");
  }
  SUBCASE("N mismatch between elements") {
    refuse([&](hid_t f) {
      coords v = coords::Zero(3, fx.s.n() + 1);
      h5::write_dataset(f, "/particles/all/velocity/value", v.data(), {1, n + 1, 3});
    }, "/particles/all/velocity/value", "does not match the accepted [any, 8, 3]");
  }
  SUBCASE("NaN position") {
    refuse([&](hid_t f) { fx.poke_frame(f, "position", 2, 1, std::nan("")); }, "position[2][1]", "not finite");
  }
  SUBCASE("infinite velocity") {
    refuse([&](hid_t f) { fx.poke_frame(f, "velocity", 5, 0, std::numeric_limits<double>::infinity()); },
           "velocity[5][0]", "not finite");
  }
  SUBCASE("grain outside the box") {
    refuse([&](hid_t f) { fx.poke_frame(f, "position", 1, 2, fx.L + 0.5); }, "position[1][2]", "outside the box");
  }
  SUBCASE("overlap beyond the bound") {
    refuse([&](hid_t f) { fx.poke_frame(f, "position", 1, 0, fx.s.x(0, 0) + 0.3); }, "overlap", "overlap by");
  }
  SUBCASE("negative species radius") {
    refuse([&](hid_t f) {
      const double r[2] = {-1.0, fx.s.species_table[1].radius};
      h5::write_dataset(f, "/parameters/species/radius", r, {2});
    }, "species[0] ('large').radius", "accepted: (0, L/2");
  }
  SUBCASE("zero species mass") {
    refuse([&](hid_t f) {
      const double m[2] = {fx.s.species_table[0].mass, 0.0};
      h5::write_dataset(f, "/parameters/species/mass", m, {2});
    }, "species[1] ('small').mass", "accepted: finite, > 0");
  }
  SUBCASE("per-grain radius disagreeing with its species") {
    refuse([&](hid_t f) {
      std::vector<double> r(fx.s.radius.data(), fx.s.radius.data() + n);
      r[4] *= 1.5;
      h5::write_dataset(f, "/particles/all/radius", r.data(), {n});
    }, "radius[4]", "differs from its species' radius");
  }
  SUBCASE("species index out of range") {
    refuse([&](hid_t f) {
      std::vector<std::int32_t> t(fx.s.type.begin(), fx.s.type.end());
      t[3] = 7;
      h5::write_dataset(f, "/particles/all/species", t.data(), {n});
    }, "/particles/all/species[3]", "accepted: 0 .. 1");
  }
  SUBCASE("duplicate ids") {
    refuse([&](hid_t f) {
      std::vector<std::int64_t> id = fx.s.id;
      id[6] = id[1];
      h5::write_dataset(f, "/particles/all/id", id.data(), {n});
    }, "id[6]", "duplicate");
  }
  SUBCASE("box not cubic") {
    refuse([&](hid_t f) {
      const double e[9] = {fx.L, 0, 0, 0, fx.L, 0, 0, 0, fx.L * 1.1};
      h5::write_dataset(f, "/particles/all/box/edges/value", e, {1, 3, 3});
    }, "/particles/all/box/edges", "not cubic");
  }
  SUBCASE("box with an xz tilt") {
    refuse([&](hid_t f) {
      const double e[9] = {fx.L, 0, 0, 0, fx.L, 0, 0.1, 0, fx.L};
      h5::write_dataset(f, "/particles/all/box/edges/value", e, {1, 3, 3});
    }, "/particles/all/box/edges/value", "only the yz tilt");
  }
  SUBCASE("box tilt that is not the Lees-Edwards offset") {
    refuse([&](hid_t f) {
      const double e[9] = {fx.L, 0, 0, 0, fx.L, 0, 0, 0.25 * fx.L, fx.L};
      h5::write_dataset(f, "/particles/all/box/edges/value", e, {1, 3, 3});
    }, "/particles/all/box/edges/value", "the offset, modulo L");
  }
  SUBCASE("the old layout: box edges a fixed [3] dataset, still read") {
    const std::string p = fx.make([&](hid_t f) {
      h5::remove_if_exists(f, "/particles/all/box/edges");
      const double e[3] = {fx.L, fx.L, fx.L};
      h5::write_dataset(f, "/particles/all/box/edges", e, {3});
    });
    const auto back = read_snapshot(p);
    CHECK(back.box.offset() == doctest::Approx(0.1 * fx.L));
    CHECK(back.box.length() == fx.L);
    CHECK(back.state.x == fx.s.x);
  }
  SUBCASE("non-periodic boundary") {
    refuse([](hid_t f) {
      h5::handle b = h5::open_group(f, "/particles/all/box");
      h5::write_attr(b, "boundary", std::vector<std::string>{"periodic", "none", "periodic"});
    }, "/particles/all/box@boundary", "value 'none'");
  }
  SUBCASE("wrong dimension") {
    refuse([](hid_t f) {
      h5::handle b = h5::open_group(f, "/particles/all/box");
      h5::write_attr(b, "dimension", 2);
    }, "/particles/all/box@dimension", "accepted: 3");
  }
  SUBCASE("non-finite time") {
    refuse([](hid_t f) {
      const double t = std::nan("");
      h5::write_dataset(f, "/particles/all/position/time", &t, {1});
    }, "/particles/all/position/time", "accepted: finite");
  }
  SUBCASE("velocity frame with another step") {
    refuse([](hid_t f) {
      const std::int64_t st = 11;
      h5::write_dataset(f, "/particles/all/velocity/step", &st, {1});
    }, "/particles/all/velocity/step", "no entry for step 10");
  }
}

TEST_CASE("H5MD snapshot: not HDF5, or no such file") {
  test::scratch_dir dir;
  test::write_text(dir.file("text.h5"), "just text\n");
  expect_refusal([&] { (void)read_snapshot(dir.file("text.h5")); }, "file", "not an HDF5 file");
  expect_refusal([&] { (void)read_snapshot(dir.file("none.h5")); }, "file", "no such file");
}

TEST_CASE("checkpoint: an inconsistent neighbour list or history is refused by name") {
  test::scratch_dir dir;
  double L = 0;
  checkpoint good;
  good.state = test::random_state(8, 4, L);
  good.box = lees_edwards_box(L);
  neighbor_list list(1.0);
  list.build(good.state.x, good.state.radius, good.box);
  good.neighbors = list.save();
  REQUIRE(good.neighbors.neighbors.size() >= 2);
  good.contact_history = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(list.pair_count()), 3);
  write_checkpoint(dir.file("ok.h5"), good);
  CHECK(read_checkpoint(dir.file("ok.h5")).neighbors.neighbors == good.neighbors.neighbors);

  const auto refuse = [&](checkpoint c, const std::string& field, const std::string& needle) {
    write_checkpoint(dir.file("bad.h5"), c);
    expect_refusal([&] { (void)read_checkpoint(dir.file("bad.h5")); }, field, needle);
  };
  SUBCASE("neighbour below its row") {
    checkpoint c = good;
    c.neighbors.neighbors[0] = 0;
    refuse(c, "/neighbor_list/neighbors[0]", "accepted:");
  }
  SUBCASE("row starts of the wrong length") {
    checkpoint c = good;
    c.neighbors.row_start.pop_back();
    refuse(c, "/neighbor_list/row_start", "N + 1 = 9");
  }
  SUBCASE("row starts rising past the pair count, then falling back (found by fuzzing)") {
    checkpoint c = good;
    c.neighbors.row_start[1] = 1000;
    refuse(c, "/neighbor_list/row_start[2]", "non-decreasing");
  }
  SUBCASE("histories not parallel to the list") {
    checkpoint c = good;
    c.contact_history = Eigen::MatrixXd::Zero(1, 3);
    refuse(c, "/contacts/history", "one row per pair");
  }
  SUBCASE("a NaN history") {
    checkpoint c = good;
    c.contact_history(0, 1) = std::nan("");
    refuse(c, "/contacts/history[0][1]", "not finite");
  }
  SUBCASE("a negative time step") {
    checkpoint c = good;
    c.dt = -1.0;
    refuse(c, "/@dt", "accepted: finite, >= 0");
  }
  SUBCASE("a NaN force") {
    checkpoint c = good;
    c.state.f(2, 3) = std::nan("");
    refuse(c, "/state/force[2][3]", "not finite");
  }
}
