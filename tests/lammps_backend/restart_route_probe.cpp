// Why the LAMMPS backend's forks do not carry the tangential springs through write_restart /
// read_restart (docs/lammps.md, "The forks carry the tangential springs"). Not a test: run it by
// hand, `build/tests/lammps_backend/restart_route_probe tests/oracle/data/packing-200.data`
// (add `change_box` to see LAMMPS refuse to move the cell of an instance read from a restart;
// LAMMPS then ends the process, its message on the screen).
//
// It shears the oracle's packing frictionally (mu = 0.3, viscoelastic, rate 1e-3, dt 0.02,
// newton on as the backend's frictional instances) in one LAMMPS instance and compares the
// springs, as pair granular's history fix holds them (lammps_springs.hpp: the per-atom records
// LAMMPS moves between ranks), before and after each step of the restart route:
//   1. `write_restart` between runs, at 40 points 37 steps apart: the command re-imposes the
//      periodic boundaries and rebuilds the ghost atoms before the history fix copies the
//      springs out of the neighbour list (FixNeighHistory::write_restart calls pre_exchange), so
//      when the ghosts have changed since the last reneighbouring, contacts through the
//      boundary are filed under the wrong partner, in the file and in the instance itself;
//   2. `read_restart` in a new instance and its setup (`run 0`), with the real mu and with mu =
//      1e30 during the setup: the setup's force evaluation rescales the springs of contacts at
//      the Coulomb limit with its full-step velocities.
#include <library.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "lammps_springs.hpp"

using edwards::lammps_detail::gather_springs;
using edwards::lammps_detail::spring_records;

namespace {

using springs_by_pair = std::map<std::pair<int, int>, std::vector<double>>;

springs_by_pair by_pair(const spring_records& r) {
  springs_by_pair m;
  for (std::size_t i = 0; i < r.by_atom.size(); ++i) {
    const auto& rec = r.by_atom[i];
    if (rec.empty()) continue;
    const auto partners = static_cast<std::size_t>(rec[0]);
    for (std::size_t k = 0; k < partners; ++k) {
      const double* p = rec.data() + 1 + k * static_cast<std::size_t>(r.values + 1);
      m[{static_cast<int>(i) + 1, static_cast<int>(p[0])}] = std::vector<double>(p + 1, p + 1 + r.values);
    }
  }
  return m;
}

struct difference {
  std::size_t before = 0, after = 0, gone = 0, added = 0, changed = 0;
  double largest = 0.0;
  [[nodiscard]] bool any() const { return gone + added + changed > 0; }
};

difference compare(const spring_records& a, const spring_records& b) {
  const auto x = by_pair(a), y = by_pair(b);
  difference d;
  d.before = x.size();
  d.after = y.size();
  for (const auto& [k, v] : x) {
    const auto it = y.find(k);
    if (it == y.end()) {
      ++d.gone;
      continue;
    }
    double most = 0.0;
    for (std::size_t c = 0; c < v.size(); ++c) most = std::max(most, std::abs(v[c] - it->second[c]));
    if (most != 0.0) ++d.changed;
    d.largest = std::max(d.largest, most);
  }
  for (const auto& [k, v] : y)
    if (!x.count(k)) ++d.added;
  return d;
}

void print(const char* what, const difference& d) {
  std::printf(
      "%s: %zu entries before, %zu after; %zu lost their partner, %zu new, %zu changed (largest change "
      "%.3g)\n",
      what, d.before, d.after, d.gone, d.added, d.changed, d.largest);
}

void* open_lammps(const std::string& log, bool screen) {
  std::vector<std::string> args{"probe", "-nocite", "-log", log};
  if (!screen) args.insert(args.end(), {"-screen", "none"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return lammps_open_no_mpi(static_cast<int>(argv.size()), argv.data(), nullptr);
}

void run(void* lmp, const std::string& line) { lammps_command(lmp, line.c_str()); }

const std::string law =
    "pair_coeff * * hertz/material 2.4 0.5 0.2 tangential mindlin NULL 1.0 {} damping viscoelastic";

std::string with_mu(const std::string& mu) {
  return law.substr(0, law.find("{}")) + mu + law.substr(law.find("{}") + 2);
}

// What a restart does not hold: the pair's settings (pair granular restores its coefficients but
// not which of its models keep a history), the neighbour settings, the time step, the fixes.
void setup_after_box(void* lmp) {
  run(lmp, "pair_style granular");
  run(lmp, with_mu("0.3"));
  run(lmp, "neighbor 0.2 bin");
  run(lmp, "neigh_modify every 1 delay 0 check yes");
  run(lmp, "timestep 0.02");
  run(lmp, "fix integrate all nve/sphere");
  run(lmp, "fix shear all deform 1 yz erate 1e-3 remap v flip yes");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s packing-200.data [change_box]\n", argv[0]);
    return 2;
  }
  const std::string data = argv[1];
  const bool try_change_box = argc > 2 && std::string(argv[2]) == "change_box";
  const std::string scratch = "/tmp/edwards_restart_probe";
  std::filesystem::create_directories(scratch);

  void* parent = open_lammps(scratch + "/parent.log", false);
  for (const char* line : {"units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
                           "comm_modify vel yes", "newton on"})
    run(parent, line);
  run(parent, "read_data " + data);
  const auto atoms = static_cast<std::size_t>(lammps_get_natoms(parent));
  setup_after_box(parent);
  double lo[3], hi[3], xy = 0.0, yz = 0.0, xz = 0.0;
  int periodic[3], changes = 0;
  lammps_extract_box(parent, lo, hi, &xy, &yz, &xz, periodic, &changes);
  const double length = hi[2] - lo[2];
  char ramp[160];
  std::snprintf(ramp, sizeof ramp, "velocity all ramp vy %.17g %.17g z %.17g %.17g sum yes", -0.5e-3 * length,
                0.5e-3 * length, lo[2], hi[2]);
  run(parent, ramp);
  run(parent, "run 1000 post no");

  int spoiled = 0;
  for (int k = 0; k < 40; ++k) {
    run(parent, "run 37 pre no post no");
    const auto before = gather_springs(parent, atoms);
    run(parent, "write_restart " + scratch + "/parent.restart");
    const auto d = compare(before, gather_springs(parent, atoms));
    if (d.any()) {
      ++spoiled;
      std::printf("write_restart at step %d: ", 1000 + 37 * (k + 1));
      print("the instance's springs before and after", d);
    }
  }
  std::printf("1. write_restart changed the springs at %d of 40 points\n", spoiled);

  const auto written = gather_springs(parent, atoms);
  run(parent, "write_restart " + scratch + "/parent.restart");
  print("   the last write (the file read below)", compare(written, gather_springs(parent, atoms)));
  for (const char* mu : {"0.3", "1e30"}) {
    void* child = open_lammps(scratch + "/child.log", false);
    run(child, "read_restart " + scratch + "/parent.restart");
    run(child, "comm_modify vel yes");
    setup_after_box(child);
    run(child, with_mu(mu));
    run(child, "run 0 post no");
    const std::string what = std::string("2. read_restart and the setup, mu = ") + mu + " during the setup";
    print(what.c_str(), compare(written, gather_springs(child, atoms)));
    lammps_close(child);
  }
  if (try_change_box) {
    void* child = open_lammps(scratch + "/child.log", true);
    run(child, "read_restart " + scratch + "/parent.restart");
    lammps_extract_box(child, lo, hi, &xy, &yz, &xz, periodic, &changes);
    char line[160];
    std::snprintf(line, sizeof line, "change_box all yz final %.17g remap none", yz + 1e-3 * 0.02 * length);
    std::printf("3. a fork's one-step lead of the cell after read_restart: %s\n", line);
    run(child, line);  // LAMMPS refuses and ends the process
    lammps_close(child);
  }
  lammps_close(parent);
  lammps_mpi_finalize();
  return 0;
}
