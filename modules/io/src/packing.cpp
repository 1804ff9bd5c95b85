#include "edwards/io/checkpoint.hpp"
#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "h5.hpp"

namespace edwards::io {

loaded_packing read_packing(const std::string& path, const validation_options& opt) {
  if (!h5::is_hdf5(path)) return read_lammps_data(path, 1.0, opt);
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
