// Raw bytes as an HDF5 checkpoint file. This reaches into the HDF5 library's own parser, which is
// not hardened against malformed files; see scripts/fuzz.sh for how its findings are treated.
#include "edwards/io/checkpoint.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz_write_file(fuzz_scratch_path(), data, size);
  edwards::io::validation_options opt;
  opt.max_grains = 5000;
  try {
    (void)edwards::io::read_checkpoint(fuzz_scratch_path(), opt);
  } catch (const edwards::io::io_error&) {
  }
  return 0;
}
