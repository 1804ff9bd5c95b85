#pragma once
// Runs the oracle deck in LAMMPS (Debian's `lmp`) and reads back the per-grain dump.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "edwards/core/types.hpp"

namespace edwards::oracle {

struct grain_record {
  vec3 x, v, f, torque;
};

inline bool lmp_available() { return std::system("lmp -h > /dev/null 2>&1") == 0; }

// id -> record, from a `write_dump ... custom id x y z vx vy vz fx fy fz tqx tqy tqz` file.
inline std::map<std::int64_t, grain_record> read_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("oracle: no dump " + path);
  std::string line;
  std::vector<std::string> columns;
  while (std::getline(in, line))
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream ls(line.substr(11));
      for (std::string c; ls >> c;) columns.push_back(c);
      break;
    }
  const std::vector<std::string> want{"id", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "tqx", "tqy", "tqz"};
  if (columns != want) throw std::runtime_error("oracle: unexpected dump columns in " + path);
  std::map<std::int64_t, grain_record> out;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    long long id = 0;
    grain_record r;
    if (!(ls >> id >> r.x[0] >> r.x[1] >> r.x[2] >> r.v[0] >> r.v[1] >> r.v[2] >> r.f[0] >> r.f[1] >> r.f[2] >>
          r.torque[0] >> r.torque[1] >> r.torque[2]))
      continue;
    out[id] = r;
  }
  return out;
}

// Runs decks/oracle.in on `data` for nsteps steps (one core, no MPI launcher) in work_dir.
inline std::map<std::int64_t, grain_record> run_oracle(const std::string& deck, const std::string& data, double mu,
                                                      double rate, long nsteps, const std::string& work_dir) {
  std::filesystem::create_directories(work_dir);
  const auto dir = std::filesystem::absolute(work_dir);
  const auto dump = (dir / "final.dump").string();
  std::filesystem::remove(dump);
  const std::string cmd = fmt::format(
      "cd '{}' && OMP_NUM_THREADS=1 lmp -nocite -in '{}' -var data '{}' -var mu {:.17g} -var rate {:.17g} "
      "-var nsteps {} -var dump '{}' -log log.lammps -screen none",
      dir.string(), std::filesystem::absolute(deck).string(), std::filesystem::absolute(data).string(), mu, rate, nsteps,
      dump);
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("oracle: lmp failed; see " + (dir / "log.lammps").string());
  return read_dump(dump);
}

}  // namespace edwards::oracle
