#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "h5.hpp"

namespace edwards::io {

loaded_packing read_packing(const std::string& path, const validation_options& opt) {
  if (h5::is_hdf5(path)) return read_snapshot(path, -1, opt);
  return read_lammps_data(path, 1.0, opt);
}

}  // namespace edwards::io
