// H5MD snapshots and trajectories: exact round trips, observables and results, crash safety,
// atomic replacement, and readability by h5py.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "io_test_support.hpp"

using namespace edwards;
using namespace edwards::io;

namespace {

run_metadata sample_metadata() {
  run_metadata m;
  m.program = "edwards";
  m.subcommand = "shear";
  m.command_line = "edwards shear --rate 1e-4 --seed 42";
  m.seed = 0xfedcba9876543210ULL;  // above 2^63: the full unsigned range must survive
  m.units.length_m = 0.075e-3;
  m.units.shear_modulus_pa = 30e9;
  m.units.density_kg_m3 = 2400.0;
  m.length_unit_name = "R_small";
  m.creation_time = "2026-01-02T03:04:05Z";
  m.author = "tester";
  m.set("shear_rate", 1e-4).set("grains", std::int64_t{50}).set("law", std::string("hertz-mindlin"));
  m.set("friction", 0.3);
  return m;
}

void check_same_state(const particle_state& a, const particle_state& b) {
  REQUIRE(a.size() == b.size());
  CHECK(a.type == b.type);
  CHECK(a.id == b.id);
  CHECK(a.x == b.x);
  CHECK(a.v == b.v);
  CHECK(a.w == b.w);
  CHECK(a.image == b.image);
  CHECK((a.radius == b.radius).all());
  CHECK((a.mass == b.mass).all());
  CHECK((a.inertia == b.inertia).all());
  REQUIRE(a.species_table.size() == b.species_table.size());
  for (std::size_t k = 0; k < a.species_table.size(); ++k) {
    CHECK(a.species_table[k].name == b.species_table[k].name);
    CHECK(a.species_table[k].radius == b.species_table[k].radius);
    CHECK(a.species_table[k].mass == b.species_table[k].mass);
    CHECK(a.species_table[k].inertia == b.species_table[k].inertia);
  }
}

}  // namespace

TEST_CASE("write_snapshot / read_snapshot round trip is bit-exact on a random 50-grain state") {
  test::scratch_dir dir;
  double L = 0;
  const particle_state s = test::random_state(50, 7, L);
  const lees_edwards_box box(L, 1.3e-3, 0.77);  // offset 7.7 > L/2
  const run_metadata meta = sample_metadata();
  const std::string path = dir.file("snap.h5");
  write_snapshot(path, s, box, 123456789012ULL, 3.25, meta);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));

  const loaded_packing p = read_snapshot(path);
  check_same_state(s, p.state);
  CHECK(p.box.length() == box.length());
  CHECK(p.box.strain() == box.strain());
  CHECK(p.box.shear_rate() == box.shear_rate());
  CHECK(p.box.offset() == box.offset());
  CHECK(p.step == 123456789012ULL);
  CHECK(p.time == 3.25);
  CHECK(p.meta == meta);
  CHECK(snapshot_frames(path) == 1);
  CHECK(read_packing(path).state.x == s.x);
}

TEST_CASE("trajectory_writer: frames are selectable, the last by default, and a wrong frame is refused") {
  test::scratch_dir dir;
  double L = 0;
  particle_state s = test::random_state(20, 3, L);
  lees_edwards_box box(L, 0.01, 0.0);
  const std::string path = dir.file("traj.h5");
  std::vector<coords> xs;
  {
    trajectory_writer w(path, sample_metadata());
    for (int frame = 0; frame < 3; ++frame) {
      s.x.row(0).array() += 0.01;  // stays inside: x < 9.2 + 0.03
      xs.push_back(s.x);
      w.append(s, box, static_cast<std::uint64_t>(100 * frame), 0.5 * frame);
      box.advance(1.0);
    }
    CHECK(w.frames() == 3);
  }
  CHECK(snapshot_frames(path) == 3);
  const auto mid = read_snapshot(path, 1);
  CHECK(mid.state.x == xs[1]);
  CHECK(mid.step == 100);
  CHECK(mid.time == 0.5);
  CHECK(mid.box.strain() == 0.01);
  const auto last = read_snapshot(path);
  CHECK(last.state.x == xs[2]);
  CHECK(last.box.strain() == 0.02);
  try {
    (void)read_snapshot(path, 3);
    FAIL("frame 3 of 3 was accepted");
  } catch (const io_error& e) {
    CHECK(e.field() == "/particles/all/position/value");
    CHECK(std::string(e.what()).find("0 .. 2") != std::string::npos);
  }
}

TEST_CASE("series, result datasets and attributes read back as written") {
  test::scratch_dir dir;
  const std::string path = dir.file("results.h5");
  series msd{"msd", "length", "mean square displacement per species", {"large", "small"}, {}, {}, {}};
  for (int k = 0; k < 5; ++k) msd.append(10 * k, 0.1 * k, Eigen::RowVector2d(k * 1.5, k * 0.25 + 1e-17));
  series empty{"empty", "", "nothing sampled", {"a"}, {}, {}, {}};
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6.000000000000001;
  {
    trajectory_writer w(path, sample_metadata());
    w.write_series(msd);
    w.write_series(empty);
    w.write_dataset("/results/fdt/matrix", m, {{"unit", std::string("energy")}, {"points", std::int64_t{6}}});
    w.write_dataset("/results/fdt/temperature", std::vector<double>{0.1, 0.2}, {});
    w.set_attribute("/results/fdt", "t_eff", 1.25e-3);
    w.set_attribute("/results/fdt/matrix", "fit", std::string("linear"));
  }
  const auto all = read_series(path);
  REQUIRE(all.size() == 2);
  const series back = read_series(path, "msd");
  CHECK(back.unit == msd.unit);
  CHECK(back.description == msd.description);
  CHECK(back.columns == msd.columns);
  CHECK(back.step == msd.step);
  CHECK(back.time == msd.time);
  CHECK(back.values == msd.values);
  CHECK(read_series(path, "empty").samples() == 0);
  CHECK_THROWS_AS((void)read_series(path, "nope"), io_error);
  CHECK(read_dataset(path, "/results/fdt/matrix") == m);
  CHECK(read_dataset(path, "/results/fdt/temperature").col(0) == Eigen::Vector2d(0.1, 0.2));
  CHECK(std::get<double>(read_attribute(path, "/results/fdt", "t_eff")) == 1.25e-3);
  CHECK(std::get<std::string>(read_attribute(path, "/results/fdt/matrix", "fit")) == "linear");
  CHECK(std::get<std::int64_t>(read_attribute(path, "/results/fdt/matrix", "points")) == 6);
}

TEST_CASE("a trajectory stays readable when the writing process is killed after a flush") {
  test::scratch_dir dir;
  const std::string path = dir.file("killed.h5");
  double L = 0;
  const particle_state s = test::random_state(10, 5, L);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    trajectory_writer w(path, sample_metadata());
    w.append(s, lees_edwards_box(L), 1, 0.1);
    w.append(s, lees_edwards_box(L), 2, 0.2);
    std::raise(SIGKILL);  // no destructor, no close
  }
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  CHECK(snapshot_frames(path) == 2);
  const auto p = read_snapshot(path);
  CHECK(p.step == 2);
  CHECK(p.state.x == s.x);
}

TEST_CASE("atomic replacement: a stale .tmp does not matter; a truncated file is a clear io_error") {
  test::scratch_dir dir;
  double L = 0;
  const particle_state s = test::random_state(30, 11, L);
  const std::string path = dir.file("atomic.h5");
  test::write_text(path + ".tmp", "left behind by a killed writer");
  write_snapshot(path, s, lees_edwards_box(L), 5, 0.5, sample_metadata());
  CHECK(read_snapshot(path).state.x == s.x);
  test::write_text(path + ".tmp", "\x89HDF\r\n\x1a\n and then nothing");  // a writer killed mid-way
  CHECK(read_snapshot(path).state.x == s.x);

  const auto size = std::filesystem::file_size(path);
  for (const double fraction : {0.0, 0.01, 0.3, 0.6, 0.95}) {
    const std::string cut = dir.file("cut.h5");
    std::filesystem::copy_file(path, cut, std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(cut, static_cast<std::uintmax_t>(fraction * static_cast<double>(size)));
    CAPTURE(fraction);
    try {
      (void)read_snapshot(cut);
      FAIL("a truncated file was read");
    } catch (const io_error& e) {
      CHECK(e.file() == cut);
    }
  }
  CHECK_THROWS_AS((void)read_snapshot(dir.file("missing.h5")), io_error);
}

TEST_CASE("read_packing tells HDF5 from LAMMPS text by content") {
  test::scratch_dir dir;
  double L = 0;
  const particle_state s = test::random_state(12, 2, L);
  write_snapshot(dir.file("a.data"), s, lees_edwards_box(L), 0, 0.0, sample_metadata());  // HDF5 despite the name
  write_lammps_data(dir.file("b.h5"), s, lees_edwards_box(L), "text despite the name");
  CHECK(read_packing(dir.file("a.data")).state.x == s.x);
  CHECK(read_packing(dir.file("b.h5")).state.x == s.x);
}

TEST_CASE("read_packing calls a file that is neither HDF5 nor LAMMPS text that, by its content") {
  test::scratch_dir dir;
  std::string junk(4096, '\0');
  std::uint32_t r = 12345;  // fixed random bytes: the test does not depend on the run
  for (auto& c : junk) {
    r = r * 1664525u + 1013904223u;
    c = static_cast<char>(r >> 24);
  }
  std::ofstream(dir.file("junk.h5"), std::ios::binary) << junk;
  std::ofstream(dir.file("prose.data")) << "a title\nthis is not a data file\n1 2 3\n";
  std::ofstream(dir.file("empty.data")).flush();
  // Text with a LAMMPS header but a defect still gets the LAMMPS reader's own message.
  std::ofstream(dir.file("no_z.data")) << "title\n\n1 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n\n"
                                          "Atoms # sphere\n\n1 1 1.0 1.0 1.0 1.0 1.0\n";
  for (const char* name : {"junk.h5", "prose.data", "empty.data"}) {
    CAPTURE(name);
    try {
      (void)read_packing(dir.file(name));
      FAIL("read");
    } catch (const io_error& e) {
      CAPTURE(e.what());
      CHECK(e.file() == dir.file(name));
      CHECK(e.field() == "file");
      CHECK(std::string(e.what()).find("neither an HDF5 file") != std::string::npos);
      CHECK(std::string(e.what()).find("nor a LAMMPS data file") != std::string::npos);
    }
  }
  try {
    (void)read_packing(dir.file("no_z.data"));
    FAIL("read");
  } catch (const io_error& e) {
    CHECK(e.field() == "zlo zhi");
  }
  std::istringstream lammps_like("LAMMPS data file via write_data\n\n200 atoms\n");
  CHECK(why_not_lammps_data(lammps_like).empty());
  std::istringstream binary(std::string("title\n\x01\x02", 8));
  CHECK(why_not_lammps_data(binary).find("byte 6 is 0x01") != std::string::npos);
}

TEST_CASE("write_snapshot output is readable by Debian's h5py with the H5MD layout") {
  const std::string py = std::string(EDWARDS_SOURCE_DIR) + "/scripts/python.sh";
  if (std::system((py + " -c 'import h5py' >/dev/null 2>&1").c_str()) != 0) {
    MESSAGE("skipped: scripts/python.sh has no h5py");
    return;
  }
  test::scratch_dir dir;
  double L = 0;
  const particle_state s = test::random_state(50, 9, L);
  const std::string path = dir.file("h5py.h5");
  const lees_edwards_box box(L, 2e-3, 0.3);
  write_snapshot(path, s, box, 77, 1.5, sample_metadata());
  char x31[64], offset[64];
  std::snprintf(x31, sizeof x31, "%a", s.x(1, 3));
  std::snprintf(offset, sizeof offset, "%a", box.offset());
  const std::string script =
      "import h5py, sys\n"
      "f = h5py.File(sys.argv[1], 'r')\n"
      "assert list(f['h5md'].attrs['version']) == [1, 1]\n"
      "assert f['h5md/creator'].attrs['name'] == 'edwards'\n"
      "assert f['h5md/author'].attrs['name'] == 'tester'\n"
      "p = f['particles/all']\n"
      "assert p['position/value'].shape == (1, 50, 3)\n"
      "assert p['position/value'][0, 3, 1] == float.fromhex(sys.argv[2])\n"
      "assert p['position/step'][0] == 77 and p['position/time'][0] == 1.5\n"
      "assert p['image/value'].shape == (1, 50, 3) and p['velocity/value'].shape == (1, 50, 3)\n"
      "assert p['box'].attrs['dimension'] == 3\n"
      "assert [str(b) for b in p['box'].attrs['boundary']] == ['periodic'] * 3\n"
      // The H5MD box: edge vectors as rows, per frame, the offset as the yz tilt (0.3 L < L/2).
      "e = p['box/edges/value']\n"
      "assert e.shape == (1, 3, 3) and list(p['box/edges/step']) == [77] and list(p['box/edges/time']) == [1.5]\n"
      "L = e[0, 0, 0]\n"
      "assert abs(L - " + std::to_string(L) + ") < 1e-5 and e[0, 1, 1] == L and e[0, 2, 2] == L\n"
      "assert e[0, 2, 1] == float.fromhex(sys.argv[3])\n"
      "assert [e[0, i, j] for i in range(3) for j in range(3) if i != j and (i, j) != (2, 1)] == [0.0] * 5\n"
      "assert p['box/lees_edwards/value'][0, 1] == float.fromhex(sys.argv[3])\n"
      // No H5MD unit attributes on reduced quantities; the system is stated once.
      "assert 'unit' not in p['position/value'].attrs and 'unit' not in p['velocity/value'].attrs\n"
      "assert 'reduced' in f['h5md/modules/units'].attrs['system']\n"
      "assert p['box'].attrs['lees_edwards_offset'] == float.fromhex(sys.argv[3])\n"
      "assert p['box'].attrs['shear_direction'] == 'y' and p['box'].attrs['gradient_direction'] == 'z'\n"
      "assert p['species'].shape == (50,) and p['id'].shape == (50,)\n"
      "assert f['parameters'].attrs['law'] == 'hertz-mindlin'\n"
      "assert f['parameters'].attrs['grains'] == 50\n"
      "assert int(f.attrs['seed']) == 0xfedcba9876543210\n"
      "assert int(f['parameters'].attrs['seed']) == 0xfedcba9876543210\n"
      "assert list(f['parameters/species/names'].asstr()[()]) == ['large', 'small']\n";
  const std::string script_path = dir.file("check.py");
  test::write_text(script_path, script);
  const std::string cmd = py + " " + script_path + " " + path + " " + x31 + " " + offset;
  CHECK(std::system(cmd.c_str()) == 0);
}
