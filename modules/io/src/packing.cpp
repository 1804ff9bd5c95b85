#include <fmt/format.h>

#include <fstream>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "h5.hpp"

namespace edwards::io {

loaded_packing read_packing(const std::string& path, const validation_options& opt) {
  if (!h5::is_hdf5(path)) {
    // Not HDF5: a LAMMPS data file, or neither. Saying "neither" up front spares the user a
    // parse error ("xlo xhi: missing header line") about a format the file was never meant to be.
    std::ifstream in(path, std::ios::binary);
    if (!in) throw io_error(path, "file", "cannot open for reading");
    if (const auto why = why_not_lammps_data(in); !why.empty())
      throw io_error(path, "file",
                     fmt::format("is neither an HDF5 file (no HDF5 signature) nor a LAMMPS data file ({}); accepted: "
                                 "an H5MD snapshot, trajectory or checkpoint written by edwards, or a LAMMPS data "
                                 "file with atom_style sphere",
                                 why));
    return read_lammps_data(path, 1.0, opt);
  }
  bool is_checkpoint = false;
  {
    h5::handle f = h5::open_file(path);
    is_checkpoint = h5::has_attr(f, "checkpoint_format_version");
  }
  if (!is_checkpoint) return read_snapshot(path, -1, opt);
  checkpoint c = read_checkpoint(path, opt);
  return {std::move(c.state), c.box, c.step, c.time, std::move(c.meta)};
}

}  // namespace edwards::io
