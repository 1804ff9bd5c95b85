// Writes the binary seed inputs of the HDF5 fuzzers: fuzz_make_corpus <dir> makes
// <dir>/snapshot/small.h5 and <dir>/checkpoint/small.h5 (4 grains each), and
// <dir>/lammps_data/written.data.
#include <filesystem>
#include <string>

#include "edwards/io/checkpoint.hpp"
#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "io_test_support.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path dir = argv[1];
  for (const char* sub : {"snapshot", "checkpoint", "lammps_data"}) std::filesystem::create_directories(dir / sub);
  double L = 0;
  const edwards::particle_state s = edwards::io::test::random_state(4, 3, L);
  const edwards::lees_edwards_box box(L, 1e-3, 0.7);
  edwards::io::run_metadata meta;
  meta.creation_time = "2026-01-01T00:00:00Z";
  meta.author = "fuzz";
  meta.code_version = "corpus";
  meta.set("rate", 1e-3);
  edwards::io::write_snapshot((dir / "snapshot/small.h5").string(), s, box, 10, 1.0, meta);
  edwards::io::write_lammps_data((dir / "lammps_data/written.data").string(), s, box, "seed corpus");
  edwards::io::checkpoint c;
  c.state = s;
  c.box = box;
  c.dt = 0.01;
  c.meta = meta;
  c.code_version = "corpus";
  edwards::neighbor_list list(1.0);
  list.build(c.state.x, c.state.radius, c.box);
  c.neighbors = list.save();
  c.contact_history = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(list.pair_count()), 3);
  edwards::io::write_checkpoint((dir / "checkpoint/small.h5").string(), c);
  return 0;
}
