// Every bad input is refused by `edwards` (run as a child process) with a non-zero exit code
// and a message on stderr naming the field: CLI options of pack, shear, fdt and anneal (unknown,
// wrong type, out of range), config files (unknown key, wrong type, out of range), input files
// and restarts that do not match their checkpoint. Bad input exits 2; nothing here may look
// like a crash (exit 1 or a signal) or be accepted.
#include <doctest/doctest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>

#include "reliability_support.hpp"

using namespace edwards;

namespace {

struct bad_case {
  std::vector<std::string> args;
  std::vector<std::string> expect;  // every one must appear in stderr
};

}  // namespace

TEST_CASE("bad invocations exit 2 with a message naming the field") {
  test::scratch_dir dir;
  const auto pack = dir.file("pack.h5");
  test::write_small_packing(pack);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.file(name)) << text;
    return dir.file(name);
  };
  // Checkpoints of a shear and an fdt run, for the restart mismatches.
  const std::vector<std::string> shear_run = {"shear", "-i", pack, "-o", dir.file("s.h5"), "--rate", "1e-2",
                                              "--steps", "40", "--progress-seconds", "0"};
  REQUIRE(test::run_edwards(shear_run, dir.file("shear_ok")).code == 0);
  const std::vector<std::string> fdt_run = {"fdt",  "-i", pack, "-o", dir.file("f.h5"), "--rate", "1e-2",
                                            "--origins", "2", "--lags", "8", "--window-strain", "1e-4",
                                            "--transient-strain", "0", "--no-figures", "--stop-after", "5",
                                            "--progress-seconds", "0"};
  REQUIRE(test::run_edwards(fdt_run, dir.file("fdt_ok")).code == 75);
  // And of an anneal run (its input and reference: the shear output above).
  const std::vector<std::string> anneal_run = {"anneal", "-i", dir.file("s.h5"), "-o", dir.file("a.h5"), "--t-dyn",
                                               "1e-5", "--equilibrate-steps", "20", "--anneal-steps", "20",
                                               "--path-steps", "20", "--quench-steps", "20", "--no-figures",
                                               "--stop-after", "5", "--progress-seconds", "0"};
  REQUIRE(test::run_edwards(anneal_run, dir.file("anneal_ok")).code == 75);
  auto anneal_with = [&](std::vector<std::string> more) {
    auto a = anneal_run;
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const auto lammps_outside = write("outside.data",
                                    "edwards test\n\n2 atoms\n1 atom types\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\n"
                                    "Atoms # sphere\n\n1 1 1.0 1.0 1.0 1.0 1.0\n2 1 1.0 1.0 3.0 3.0 9.5\n");
  const auto not_hdf5 = write("garbage.h5", "this is not an HDF5 file\n");
  std::string bytes(2048, '\0');
  std::uint32_t lcg = 7;  // fixed pseudo-random bytes, as a damaged or foreign binary file has
  for (auto& c : bytes) {
    lcg = lcg * 1664525u + 1013904223u;
    c = static_cast<char>(lcg >> 24);
  }
  const auto junk = write("junk.h5", bytes);
  const std::string neither = "is neither an HDF5 file (no HDF5 signature) nor a LAMMPS data file";

  const std::vector<bad_case> cases = {
      // Command-line options: out of range, wrong type, unknown.
      {{"shear", "-i", pack, "--rate", "-1"}, {"shear_rate = -1", "accepted", "--rate"}},
      {{"shear", "-i", pack, "--rate", "fast"}, {"--rate", "fast"}},
      {{"shear", "-i", pack, "--strain", "0"}, {"strain = 0", "accepted"}},
      {{"shear", "-i", pack, "--strain", "inf"}, {"strain = inf", "finite"}},
      {{"shear", "-i", pack, "--dt", "-0.1"}, {"dt = -0.1", "--dt"}},
      {{"shear", "-i", pack, "--dt", "1e9"}, {"dt", "t_c"}},
      {{"shear", "-i", pack, "--profile-bins", "1"}, {"profile_bins = 1", "[2, 1000]"}},
      {{"shear", "-i", pack, "--friction", "-0.3"}, {"friction = -0.3", "--friction"}},
      {{"shear", "-i", pack, "--damping", "sticky"}, {"damping = 'sticky'", "viscoelastic"}},
      {{"shear", "-i", pack, "--damping", "restitution", "--restitution", "1.5"}, {"restitution = 1.5", "(0, 1]"}},
      {{"shear", "-i", pack, "--poisson-ratio", "0.7"}, {"poisson_ratio = 0.7", "--poisson-ratio"}},
      {{"shear", "-i", pack, "--checkpoint-seconds", "-5"}, {"checkpoint_seconds = -5", "--checkpoint-seconds"}},
      {{"shear", "-i", pack, "--progress-seconds", "nan"}, {"progress_seconds = nan"}},
      {{"shear", "-i", pack, "--steps", "-3"}, {"--steps", "-3"}},
      {{"shear", "-i", pack, "--steps", "1e18"}, {"--steps", "1e18"}},
      {{"shear", "-i", pack, "--steps", "1000000000000000000"}, {"steps = 1e+18", "[0, 1e+15]"}},
      {{"fdt", "-i", pack, "--lags", "-8"}, {"--lags", "-8"}},
      {{"shear", "-i", pack, "--no-such-option", "1"}, {"--no-such-option"}},
      {{"fdt", "-i", pack, "--origins", "1"}, {"origins = 1", "--origins"}},
      {{"fdt", "-i", pack, "--lags", "2"}, {"lags = 2", "--lags"}},
      {{"fdt", "-i", pack, "--force", "-1e-5"}, {"forces = -1e-05", "--force"}},
      {{"fdt", "-i", pack, "--window-strain", "0"}, {"window_strain = 0", "--window-strain"}},
      {{"fdt", "-i", pack, "--rate", "0"}, {"shear_rate = 0", "--rate"}},
      {{"fdt", "-i", pack, "--einstein-factor", "0"}, {"einstein_factor"}},
      {{"fdt", "-i", pack, "--seed", "minus"}, {"--seed"}},
      {{"fdt", "-i", pack, "--axes", "y"}, {"--axes", "y"}},
      {{"pack", "--grains", "1"}, {"grains = 1", "--grains"}},
      {{"pack", "--large-fraction", "2"}, {"large_fraction = 2", "--large-fraction"}},
      {{"pack", "--pressure", "-1"}, {"target_pressure = -1", "--pressure"}},
      {{"pack", "--grains", "many"}, {"--grains", "many"}},
      {{"reproduce", "--pooled-packings", "2"}, {"--pooled-packings = 2", "4 to 256"}},
      {{"reproduce", "--pooled-packings", "many"}, {"--pooled-packings = many", "accepted"}},
      {{}, {"subcommand"}},
      // Config files: unknown key, wrong type, out of range.
      {{"--config", write("unknown.ini", "[shear]\nbogus_key = 1\n"), "shear", "-i", pack}, {"bogus_key"}},
      {{"--config", write("type.ini", "[shear]\nrate = fast\n"), "shear", "-i", pack}, {"rate", "fast"}},
      {{"--config", write("range.ini", "[fdt]\nlags = 3\n"), "fdt", "-i", pack}, {"lags = 3", "--lags"}},
      {{"--config", dir.file("missing.ini"), "shear", "-i", pack}, {"missing.ini"}},
      // The same after the subcommand, as most people type it.
      {{"shear", "-i", pack, "--config", write("after.ini", "[shear]\nrate = -1\n")}, {"shear_rate = -1", "--rate"}},
      {{"shear", "--config", write("after_unknown.ini", "[shear]\nbogus_key = 1\n"), "-i", pack}, {"bogus_key"}},
      {{"fdt", "-i", pack, "--config", dir.file("missing.ini")}, {"missing.ini"}},
      // Input files: missing, not HDF5, a grain outside the box.
      {{"shear", "-i", dir.file("missing.h5")}, {"missing.h5"}},
      {{"shear", "-i", not_hdf5}, {"garbage.h5", neither}},
      {{"shear", "-i", junk}, {"junk.h5", neither, "binary"}},
      {{"fdt", "-i", junk}, {"junk.h5", neither}},
      {{"shear", "-i", lammps_outside}, {"outside.data", "Atoms: line 12", "outside the box"}},
      // pool: an interrupted fdt run, another subcommand's output, a missing file.
      {{"pool", dir.file("f.h5"), "-o", dir.file("p.h5"), "--no-figures"}, {"f.h5", "interrupted"}},
      {{"pool", dir.file("s.h5"), "-o", dir.file("p.h5"), "--no-figures"}, {"s.h5", "not an fdt output"}},
      {{"pool", dir.file("missing.h5")}, {"missing.h5"}},
      // Restarts: missing file, another protocol, other parameters.
      {{"shear", "--restart", dir.file("none.ckpt.h5")}, {"--restart", "none.ckpt.h5"}},
      {{"shear", "--restart", dir.file("f.ckpt.h5"), "-o", dir.file("x.h5")}, {"protocol = 'fdt'"}},
      {{"fdt", "--restart", dir.file("s.ckpt.h5"), "-o", dir.file("y.h5"), "--no-figures"}, {"protocol = 'shear'"}},
      {{"shear", "--restart", dir.file("s.ckpt.h5"), "-o", dir.file("s.h5"), "--rate", "2e-2", "--steps", "40"},
       {"shear_rate (--rate) = 0.02", "0.01"}},
      {{"shear", "--restart", not_hdf5}, {"garbage.h5"}},
      // anneal: options and restarts.
      {{"anneal", "-i", dir.file("s.h5"), "--t-dyn", "1e-5", "--gamma", "-1"}, {"gamma = -1", "--gamma"}},
      {{"anneal", "-i", dir.file("s.h5"), "--t-dyn", "1e-5", "--checkpoint-every", "-3"}, {"--checkpoint-every", "-3"}},
      {{"anneal", "-i", dir.file("s.h5"), "--t-dyn", "1e-5", "--restart", dir.file("s.ckpt.h5"), "-o",
        dir.file("z.h5"), "--no-figures"},
       {"protocol = 'shear'"}},
      {{"shear", "--restart", dir.file("a.ckpt.h5"), "-o", dir.file("w.h5")}, {"protocol = 'anneal'"}},
      {anneal_with({"--restart", dir.file("a.ckpt.h5"), "--t-star-b", "1e-3"}),
       {"t_star_b (--t-star-b) = 0.001", "0.00034"}},
  };
  // A config file after the subcommand is applied, not merely accepted: its steps and output
  // name take effect.
  {
    const auto good = write("good.toml", "[shear]\nrate = 1e-2\nsteps = 20\nprogress-seconds = 0\noutput = \"" +
                                             dir.file("from_config.h5") + "\"\n");
    const auto r0 = test::run_edwards({"shear", "-i", pack, "--config", good}, dir.file("config_after"));
    CAPTURE(r0.err);
    CHECK(r0.code == 0);
    CHECK(std::filesystem::exists(dir.file("from_config.h5")));
    const auto r1 = test::run_edwards({"shear", "--threads", "1", "-i", pack, "-o", dir.file("threads.h5"), "--steps",
                                       "20", "--progress-seconds", "0"},
                                      dir.file("threads_after"));
    CAPTURE(r1.err);
    CHECK(r1.code == 0);
  }
  int tried = 0;
  for (const auto& c : cases) {
    std::string cmd = "edwards";
    for (const auto& a : c.args) cmd += " " + a;
    CAPTURE(cmd);
    const auto r = test::run_edwards(c.args, dir.file("case" + std::to_string(tried++)));
    CAPTURE(r.err);
    CHECK(r.code == 2);
    for (const auto& e : c.expect) {
      CAPTURE(e);
      CHECK(r.err.find(e) != std::string::npos);
    }
  }
  MESSAGE(tried << " bad invocations tried");
  CHECK(tried >= 20);
}
