// Example 05: write your own observable and store what it measures in HDF5.
//
// What it teaches
//  - The `observable` concept (edwards/observables/observable.hpp): sample(observation),
//    reset(), name() and result() -> std::vector<series>. An observable reads the state and never
//    changes it, and knows nothing of the dynamics that made it: this one would work unchanged on
//    the auxiliary-model sampler or on a LAMMPS trajectory read back from a file.
//  - `series` (edwards/core/series.hpp), the common currency: named columns, one row per sample,
//    with step and time. Observables fill it, the analysis reads it, the writer stores it.
//  - observable_set runs your observable next to the stock ones (here `energy`).
//  - io::trajectory_writer (edwards/io/trajectory_writer.hpp) writes an H5MD file: frames of the
//    particles and /observables/<name> for every series; io::read_series reads one back.
//
// The observable: overlap statistics of the contact network, found from the positions alone
// (contact_pairs): mean overlap, largest relative overlap, number of contacts, and the Hertz
// energy sum (2/5) K_n sqrt(R_eff) delta^(5/2) recomputed from the overlaps.
//
// What it checks (exit code 1 if not): at every sample of a short shear, the Hertz energy the
// observable recomputes equals the elastic energy of the pair loop (the `energy` observable) to
// round-off, an independent check of both; the series read back from the file is the one sampled.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/series_tools.hpp"
#include "edwards/protocols/sheared_system.hpp"

using namespace edwards;

class overlap_statistics {
 public:
  explicit overlap_statistics(double k_n) : k_n_(k_n) {}

  void sample(const observation& obs) {
    const auto& s = obs.state;
    double sum = 0.0, largest = 0.0, hertz = 0.0;
    const auto pairs = contact_pairs(s, obs.box);
    for (const auto& p : pairs) {
      const double ri = s.radius[p.i], rj = s.radius[p.j];
      const double d = obs.box.minimum_image(vec3(s.x.col(p.i) - s.x.col(p.j))).norm();
      const double delta = ri + rj - d;
      sum += delta;
      largest = std::max(largest, delta / std::min(ri, rj));
      hertz += 0.4 * k_n_ * std::sqrt(ri * rj / (ri + rj)) * std::pow(delta, 2.5);
    }
    const double n = static_cast<double>(pairs.size());
    Eigen::RowVectorXd row(4);
    row << (pairs.empty() ? 0.0 : sum / n), largest, n, hertz;
    series_.append(static_cast<long long>(obs.step), obs.time, row);
  }
  void reset() { series_ = empty(); }
  [[nodiscard]] std::string name() const { return "overlap"; }
  [[nodiscard]] std::vector<series> result() const { return {series_}; }

 private:
  static series empty() {
    return {"overlap", "", "contact overlaps from the positions: mean delta, max delta / R_min, contacts, Hertz energy",
            {"mean_delta", "max_relative_delta", "contacts", "hertz_energy"}, {}, {}, {}};
  }
  double k_n_;
  series series_ = empty();
};
static_assert(observable<overlap_statistics>, "overlap_statistics models the observable concept");

int main() {
  packing_parameters pp;
  pp.grains = 64;
  pp.seed = 5;
  const packing pk = prepare_packing(pp);
  const contact_parameters contact;  // frictionless Hertz, viscoelastic damping
  const double rate = 1e-4, strain = 0.1;
  const double dt = choose_time_step(0.0, pk.state, pk.box, contact);

  observable_set obs;
  obs.add(overlap_statistics{contact.k_n()});
  obs.add(energy{});
  io::run_metadata meta;
  meta.subcommand = "example_05_custom_observable";
  meta.set("shear_rate", rate).set("dt", dt);
  const std::string path = "example_05_overlap.h5";
  io::trajectory_writer out(path, meta);

  with_contact_law(contact, [&](auto law) {
    lees_edwards_box box = pk.box;
    box.set_shear_rate(rate);
    auto md = make_sheared_dynamics(pk.state, box, law, dt);
    md.impose_streaming_profile();
    md.compute_forces();
    out.append(md.state(), md.box(), md.step_count(), md.time());
    const auto steps = static_cast<std::uint64_t>(strain / (rate * dt));
    for (std::uint64_t k = 0; k <= steps; ++k) {
      if (k > 0) md.step();
      if (k % 100 == 0) obs.sample(observe(md));
    }
    out.append(md.state(), md.box(), md.step_count(), md.time());
    return 0;
  });
  for (const auto& s : obs.result()) out.write_series(s);
  out.close();

  const auto results = obs.result();
  const series& ov = find_series(results, "overlap");
  const series& en = find_series(results, "energy");
  fmt::print("{:>8} {:>12} {:>14} {:>9} {:>13} {:>13}\n", "strain", "mean delta", "max delta/R", "contacts",
             "E (overlaps)", "E (pair loop)");
  double worst = 0.0;
  for (Eigen::Index k = 0; k < ov.samples(); ++k) {
    const double e_loop = en.values(k, column_index(en, "E"));
    worst = std::max(worst, std::abs(ov.values(k, 3) / e_loop - 1.0));
    if (k % 5 == 0)
      fmt::print("{:>8.3f} {:>12.4e} {:>14.4e} {:>9.0f} {:>13.6e} {:>13.6e}\n", rate * ov.time[static_cast<std::size_t>(k)],
                 ov.values(k, 0), ov.values(k, 1), ov.values(k, 2), ov.values(k, 3), e_loop);
  }
  const series back = io::read_series(path, "overlap");
  fmt::print("largest relative difference of the two energies: {:.1e}; written to {}\n", worst, path);

  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };
  check(ov.samples() > 10, "the observable was sampled");
  check(worst < 1e-10, "Hertz energy from the overlaps equals the pair loop's elastic energy");
  check(back.columns == ov.columns && back.step == ov.step && back.values == ov.values,
        "the series read back from HDF5 is the one sampled");
  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
