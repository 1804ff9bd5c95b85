#pragma once
// A small `edwards anneal` for the reliability tests: the 32-grain packing and the protocol of
// tests/experiments_anneal (temperatures in units of the packing), with shorter stages, in
// memory (run_anneal) and as command-line options with an input file (`edwards anneal`).
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "edwards/core/rng.hpp"
#include "edwards/ensembles/blocked_state.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/anneal.hpp"
#include "edwards/protocols/packing.hpp"
#include "packing_support.hpp"

namespace edwards::test {

// Jammed at phi = 0.70, well above jamming (the small cell cannot unjam at high T*); made once.
inline const io::loaded_packing& anneal_packing() {
  static const io::loaded_packing start = [] {
    packing_parameters pp;
    pp.grains = 32;
    pp.target_fraction = 0.70;
    pp.seed = 3;
    return testing::prepared(pp);
  }();
  return start;
}

inline const blocked_state_report& anneal_packing_report() {
  static const blocked_state_report r = report_blocked_state(anneal_packing().state, anneal_packing().box);
  return r;
}

// Energies standing in for the shear run: normal around E0 with sd E0 / 10.
inline std::vector<double> anneal_reference_energies() {
  const double e0 = anneal_packing_report().energy;
  const counter_rng rng(11);
  std::vector<double> e;
  for (std::uint64_t i = 0; e.size() < 400; ++i)
    for (double z : rng.normal4(0, i, 0).z) e.push_back(e0 * (1.0 + 0.1 * z));
  return e;
}

inline shear_reference anneal_reference() { return make_shear_reference(anneal_reference_energies(), {}, 10); }

struct anneal_stage_steps {
  std::uint64_t equilibrate, anneal, path, quench;
};

// The paper's temperatures in units of this packing (see tests/experiments_anneal), T* lowered
// first; the scan has 3 points (2 endpoints besides path 1), route 2 and the replica run.
inline anneal_parameters anneal_protocol(const anneal_stage_steps& n) {
  const auto& r = anneal_packing_report();
  const double f2 = r.mean_contact_force * r.mean_contact_force, e0 = r.energy;
  anneal_parameters p;
  p.t_star_a = 7.0 * e0;
  p.t_aux_a = 0.017 * f2;
  p.t_star_b = 0.07 * e0;
  p.t_aux_b = p.t_aux_a;
  p.t_aux_final = 1e-8 * f2;
  p.quench_temperature = 1e-8 * f2;
  p.t_dyn = 0.0125 * e0;
  p.path_order = "t_star_first";
  p.equilibrate_steps = n.equilibrate;
  p.anneal_steps = n.anneal;
  p.path_steps = n.path;
  p.quench_steps = n.quench;
  p.scan_points = 3;
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  return p;
}

// The input file of `edwards anneal`: the packing as one frame and the energies as the series
// "energy" (what read_shear_reference takes from an fdt or shear file).
inline void write_anneal_input(const std::string& path) {
  const auto& start = anneal_packing();
  io::run_metadata meta;
  meta.subcommand = "shear";
  io::trajectory_writer w(path, meta);
  w.append(start.state, start.box, 0, 0.0);
  series e{"energy", "energy", "elastic energy (synthetic)", {"E"}, {}, {}, {}};
  const auto energies = anneal_reference_energies();
  for (std::size_t k = 0; k < energies.size(); ++k)
    e.append(static_cast<long long>(k), static_cast<double>(k), Eigen::RowVectorXd::Constant(1, energies[k]));
  w.write_series(e);
  w.close();
}

// `edwards anneal` options for anneal_protocol(n), without the scan (paths 1-3, route 2, replica).
inline std::vector<std::string> anneal_arguments(const std::string& input, const anneal_stage_steps& n) {
  const auto p = anneal_protocol(n);
  const auto g = [](double v) { return fmt::format("{}", v); };  // shortest round-trip text
  return {"anneal", "-i", input, "--t-star-a", g(p.t_star_a), "--t-aux-a", g(p.t_aux_a), "--t-star-b",
          g(p.t_star_b), "--t-aux-b", g(p.t_aux_b), "--t-aux-final", g(p.t_aux_final), "--quench-temperature",
          g(p.quench_temperature), "--t-dyn", g(p.t_dyn), "--path-order", p.path_order, "--equilibrate-steps",
          std::to_string(n.equilibrate), "--anneal-steps", std::to_string(n.anneal), "--path-steps",
          std::to_string(n.path), "--quench-steps", std::to_string(n.quench), "--no-scan", "--no-figures",
          "--progress-seconds", "0"};
}

}  // namespace edwards::test
