// LAMMPS data files (atom_style sphere): round trips, the Lees-Edwards offset as the yz tilt,
// species from diameters, and reading LAMMPS's own sheared-cell convention.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "edwards/io/lammps_data.hpp"
#include "io_test_support.hpp"

using namespace edwards;
using namespace edwards::io;

namespace {
double tilt_yz(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.find("xy xz yz") != std::string::npos) {
      std::istringstream l(line);
      double xy = 0, xz = 0, yz = 0;
      l >> xy >> xz >> yz;
      return yz;
    }
  return NAN;
}
}  // namespace

TEST_CASE("LAMMPS data round trip: positions, velocities, ids, images, species, offset") {
  double L = 0;
  const particle_state s = test::random_state(50, 13, L);
  for (const double strain : {0.0, 0.2, 0.5, 0.77, 1.93}) {
    CAPTURE(strain);
    const lees_edwards_box box(L, 0.0, strain);
    std::ostringstream out;
    write_lammps_data(out, s, box, "round trip");
    const double yz = tilt_yz(out.str());
    // |yz| <= L/2 as LAMMPS requires, and yz = D or D - L.
    CHECK(std::abs(yz) <= 0.5 * L);
    CHECK(std::fmod(yz + L, L) == doctest::Approx(box.offset()).epsilon(1e-14));
    std::istringstream in(out.str());
    const loaded_packing p = parse_lammps_data(in, "memory");
    CHECK(p.box.length() == L);
    // The offset survives to rounding of one subtraction of L (relative to L).
    CHECK(std::abs(p.box.offset() - box.offset()) <= 4e-16 * L);
    REQUIRE(p.state.size() == s.size());
    CHECK(p.state.id == s.id);
    CHECK(p.state.type == s.type);
    CHECK(p.state.image == s.image);
    // Written with 17 digits, read by from_chars: exact (the contract is 1e-15 relative).
    CHECK(p.state.x == s.x);
    CHECK(p.state.v == s.v);
    CHECK(p.state.w == s.w);
    REQUIRE(p.state.species_table.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
      CHECK(p.state.species_table[k].radius == s.species_table[k].radius);
      // Mass goes through density = m / (pi d^3 / 6) and back: a few ulps.
      CHECK(p.state.species_table[k].mass == doctest::Approx(s.species_table[k].mass).epsilon(1e-15));
    }
  }
}

TEST_CASE("LAMMPS data file on disk, and the file's offset beyond L/2 maps to a negative tilt") {
  test::scratch_dir dir;
  double L = 0;
  const particle_state s = test::random_state(27, 4, L);
  const lees_edwards_box box(L, 0.0, 0.8);  // D = 0.8 L
  write_lammps_data(dir.file("p.data"), s, box, "comment\nwith newline");
  const auto p = read_lammps_data(dir.file("p.data"));
  CHECK(p.state.x == s.x);
  CHECK(p.box.offset() == doctest::Approx(0.8 * L).epsilon(1e-15));
  CHECK(p.meta.find("lammps_title") != nullptr);
}

TEST_CASE("LAMMPS's own convention: atoms in the sheared cell, lo != 0, types sharing a diameter, labels") {
  // L = 10 from -5 to 5, yz = -3 (offset D = 7). Atom 2 sits in LAMMPS's sheared cell but
  // outside the cube in y; it must come back by one period in y, its iy flag following.
  const std::string text =
      "LAMMPS data file via write_data, version 2Aug2023, timestep = 4200, units = lj\n"
      "\n"
      "3 atoms\n"
      "3 atom types\n"
      "-5 5 xlo xhi\n"
      "-5 5 ylo yhi\n"
      "-5 5 zlo zhi\n"
      "0 0 -3 xy xz yz\n"
      "\n"
      "Atom Type Labels\n"
      "\n"
      "1 big\n"
      "2 small\n"
      "3 big_too\n"
      "\n"
      "Pair Coeffs # granular\n"
      "\n"
      "1 hertz/material 1 0.1 0.2\n"
      "2 hertz/material 1 0.1 0.2\n"
      "3 hertz/material 1 0.1 0.2\n"
      "\n"
      "Atoms # sphere\n"
      "\n"
      "1 3 2 1.5 0 0 0 0 0 0\n"
      "2 2 1.4 1.5 1 -7.2 3 0 1 0\n"
      "3 1 2 1.5 -2 2 -4 0 0 0\n"
      "\n"
      "Velocities\n"
      "\n"
      "3 1 2 3 4 5 6\n"
      "1 0 0 0 0 0 0\n"
      "2 -1 -2 -3 -4 -5 -6\n";
  std::istringstream in(text);
  const auto p = parse_lammps_data(in, "lammps.data");
  CHECK(p.step == 4200);
  CHECK(p.box.length() == 10.0);
  CHECK(p.box.offset() == doctest::Approx(7.0));
  // Species by diameter in type order: type 1 (d = 2, "big") first, then type 2 (d = 1.4);
  // type 3 has diameter 2 too and joins species 0.
  REQUIRE(p.state.species_table.size() == 2);
  CHECK(p.state.species_table[0].name == "big");
  CHECK(p.state.species_table[0].radius == 1.0);
  CHECK(p.state.species_table[1].name == "small");
  CHECK(p.state.type == std::vector<int>{0, 1, 0});
  CHECK(p.state.species_table[0].mass == doctest::Approx(1.5 * std::numbers::pi * 8.0 / 6.0));
  CHECK(p.state.species_table[0].inertia == doctest::Approx(0.4 * p.state.species_table[0].mass));
  // Atom 2: relative to lo, (6, -2.2, 8): y - yz z / L = -2.2 + 2.4 = 0.2, in the sheared cell;
  // brought to the cube at y = 7.8, its flag iy = 1 lowered by the one period.
  CHECK(p.state.x.col(1).isApprox(vec3(6.0, 7.8, 8.0)));
  CHECK(p.state.image.col(1) == Eigen::Vector3i(0, 0, 0));
  CHECK(p.state.x.col(2).isApprox(vec3(3.0, 7.0, 1.0)));
  CHECK(p.state.v.col(2) == vec3(1, 2, 3));
  CHECK(p.state.w.col(1) == vec3(-4, -5, -6));
}
