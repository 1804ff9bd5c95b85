// `edwards shear --backend lammps` stopped (--stop-after) and continued (--restart, a fresh
// process each time) against the uninterrupted run with checkpoints at the same steps: every
// dataset of the output and every number of summary.json identical (docs/lammps.md,
// "Checkpoints of shear --backend lammps"). And what a restart refuses across the backends.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "reliability/reliability_support.hpp"

namespace {

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("edwards_test_lammps_shear_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::string> shear_args(const std::string& mu, const std::string& output) {
  return {"shear", "-i", std::string(ORACLE_DATA_DIR) + "/packing-200.data", "--rate", "1e-3", "--steps", "400",
          "--sample-every", "20", "--frame-every", "100", "--backend", "lammps", "--mu", mu,
          "--checkpoint-every", "150", "--checkpoint-seconds", "0", "--progress-seconds", "0", "-o", output};
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// summary.json's lines but those that name the run rather than its results (command line,
// creation time, output path, the restart's own record).
std::vector<std::string> summary_numbers(const std::string& output) {
  std::istringstream in(edwards::test::read_text(output.substr(0, output.size() - 3) + ".summary.json"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (l.find("\"command_line\"") == std::string::npos && l.find("\"creation_time\"") == std::string::npos &&
        l.find("\"output\"") == std::string::npos && l.find("restart") == std::string::npos) {
      if (!l.empty() && l.back() == ',') l.pop_back();  // the last of an object in one file, not in the other
      lines.push_back(l);
    }
  return lines;
}

}  // namespace

TEST_CASE("shear --backend lammps stopped and restarted in fresh processes: every dataset and summary number identical") {
  using edwards::test::run_edwards;
  for (const std::string mu : {"0.3", "0"}) {
    CAPTURE(mu);
    const auto whole = scratch("whole" + mu + ".h5");
    const auto part = scratch("part" + mu + ".h5");
    const auto ckpt = scratch("part" + mu + ".ckpt.h5");
    const auto w = run_edwards(shear_args(mu, whole), scratch("whole" + mu));
    REQUIRE_MESSAGE(w.code == 0, w.err);
    // Stopped at 150 and (restarted) at 300: two restarts, each a new process; the checkpoints
    // at 150 and 300 are also the uninterrupted run's (--checkpoint-every 150).
    auto r = run_edwards(with(shear_args(mu, part), {"--stop-after", "150"}), scratch("part" + mu + "-0"));
    REQUIRE_MESSAGE(r.code == 75, r.err);
    CHECK((r.out + r.err).find("stop requested at step 150") != std::string::npos);
    int restarts = 0;
    while (r.code == 75 && restarts < 5) {
      r = run_edwards(with(shear_args(mu, part), {"--stop-after", "150", "--restart", ckpt}),
                      scratch("part" + mu + "-" + std::to_string(++restarts)));
      CHECK((r.out + r.err).find("restarting from") != std::string::npos);
    }
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CHECK(restarts == 2);
    const auto diff = edwards::test::differing_datasets(whole, part);
    for (const auto& d : diff) MESSAGE("differs: " << d);
    CHECK(diff.empty());
    const auto a = summary_numbers(whole);
    const auto b = summary_numbers(part);
    CHECK(a.size() > 40);
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k] == b[k]);
  }
}

TEST_CASE("shear --restart refuses a checkpoint of the other backend, naming what it accepts") {
  using edwards::test::run_edwards;
  const auto out = scratch("refuse.h5");
  const auto ckpt = scratch("refuse.ckpt.h5");
  REQUIRE(run_edwards(with(shear_args("0.3", out), {"--stop-after", "40"}), scratch("refuse-0")).code == 75);
  // The LAMMPS checkpoint, continued natively.
  std::vector<std::string> native = shear_args("0.3", out);
  native.erase(native.begin() + 11, native.begin() + 13);  // --backend lammps
  const auto n = run_edwards(with(native, {"--restart", ckpt}), scratch("refuse-1"));
  CHECK(n.code != 0);
  CHECK((n.out + n.err).find("written by shear --backend lammps (accepted: a native shear checkpoint") != std::string::npos);
  // A native checkpoint, continued with --backend lammps.
  const auto nout = scratch("refuse-native.h5");
  const auto nckpt = scratch("refuse-native.ckpt.h5");
  native.back() = nout;
  REQUIRE(run_edwards(with(native, {"--stop-after", "40"}), scratch("refuse-2")).code == 75);
  const auto l = run_edwards(with(shear_args("0.3", nout), {"--restart", nckpt}), scratch("refuse-3"));
  CHECK(l.code != 0);
  CHECK((l.out + l.err).find("a native shear checkpoint (accepted: one written by shear --backend lammps") != std::string::npos);
}
