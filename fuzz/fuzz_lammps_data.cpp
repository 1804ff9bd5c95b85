// LAMMPS data text straight into the stream parser: the only acceptable failure is io_error.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "edwards/io/lammps_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  edwards::io::validation_options opt;
  opt.max_grains = 5000;  // keeps each run fast; the limit itself is exercised too
  try {
    (void)edwards::io::parse_lammps_data(in, "fuzz.data", 1.0, opt);
  } catch (const edwards::io::io_error&) {
  }
  return 0;
}
