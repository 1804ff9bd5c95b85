#pragma once
// Pieces shared by the HDF5 writers and readers: metadata, species table, checked dataset reads.
#include <string>
#include <vector>

#include "edwards/core/species.hpp"
#include "edwards/core/types.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"
#include "edwards/io/run_metadata.hpp"
#include "h5.hpp"

namespace edwards::io::detail {

void write_metadata(hid_t file, const run_metadata& meta);
run_metadata read_metadata(hid_t file);

void write_species(hid_t loc, const std::string& group, const std::vector<species>& table);
std::vector<species> read_species(hid_t loc, const std::string& group);

void write_coords(hid_t loc, const std::string& path, const coords& x);
void write_images(hid_t loc, const std::string& path, const images& im);

// Reads a dataset after checking rank, every dimension (-1 = any, returned through `dims`) and
// type class; mismatches are io_errors naming the dataset, the shape found and the one expected.
h5::shape check_shape(hid_t loc, const std::string& path, const std::vector<long long>& expected, bool integer);
std::vector<double> read_doubles(hid_t loc, const std::string& path, std::size_t n);
std::vector<std::int64_t> read_int64s(hid_t loc, const std::string& path, std::size_t n);
std::vector<std::int32_t> read_int32s(hid_t loc, const std::string& path, std::size_t n);
coords read_coords(hid_t loc, const std::string& path, Eigen::Index n);
images read_images(hid_t loc, const std::string& path, Eigen::Index n);
std::string shape_string(const std::vector<hsize_t>& dims);

// The yz tilt of the triclinic cell of a Lees-Edwards box: the offset D in [0, L) as D, or D - L
// when D > L/2, LAMMPS's range |yz| <= L/2 (the lattice is the same). H5MD box edges and LAMMPS
// data files both write it.
double yz_tilt(const lees_edwards_box& box);

// Atomic replacement: fsync the finished temporary file, rename it over `path`, fsync the directory.
void commit_file(const std::string& tmp, const std::string& path);

}  // namespace edwards::io::detail
