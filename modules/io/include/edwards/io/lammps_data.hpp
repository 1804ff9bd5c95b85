#pragma once
#include <iosfwd>
#include <string>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/io/snapshot.hpp"

namespace edwards::io {

// LAMMPS data files, atom_style sphere: Atoms lines "id type diameter density x y z ix iy iz",
// a Velocities section "id vx vy vz wx wy wz", and a triclinic box whose only tilt is yz: the
// Lees-Edwards offset D in [0, L) is written as yz = D, or D - L when D > L/2 (LAMMPS wants
// |yz| <= L/2); flow along y, gradient along z. Types are species index + 1; numbers are
// written with 17 significant digits, so they read back exactly. Written atomically.
void write_lammps_data(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                       const std::string& comment);
void write_lammps_data(std::ostream& out, const particle_state& s, const lees_edwards_box& box,
                       const std::string& comment);

// Reads such a file. Mass = density pi d^3 / 6, inertia = (2/5) m R^2. Types sharing a diameter
// share a species; species are numbered in the order of the lowest LAMMPS type that has them and
// must have one density. Positions are taken relative to (xlo, ylo, zlo); positions in LAMMPS's
// sheared cell are brought into the cube by whole periods in y (image flags follow). The box
// gets strain = D / L and shear_rate 0. A "timestep = N" in the title line sets the step.
// Lines of 6 or 9 columns (no density column) take density_default. Sections Pair Coeffs,
// PairIJ Coeffs and Atom Type Labels are skipped (labels name the species); sections without
// sense for spheres (Masses, Bonds, ...) and tilts xy, xz are refused. Validated; io_error.
loaded_packing read_lammps_data(const std::string& path, double density_default = 1.0,
                                const validation_options& opt = {});
// The same from a stream (no disk access; `source` names it in errors).
loaded_packing parse_lammps_data(std::istream& in, const std::string& source, double density_default = 1.0,
                                 const validation_options& opt = {});

// Whether a stream could be a LAMMPS data file, judged from its first 64 KiB before parsing it:
// "" when it is text (no control bytes but tab, CR, LF, FF; UTF-8 is fine) with at least one
// header line LAMMPS writes ("N atoms", "lo hi xlo xhi", ...) or an "Atoms" section, else why
// not (e.g. "byte 3 is 0x00: binary, not text"). read_packing uses it so that a file that is
// neither HDF5 nor LAMMPS is called that, not refused for a missing "xlo xhi" line.
std::string why_not_lammps_data(std::istream& in);

}  // namespace edwards::io
