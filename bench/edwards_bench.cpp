// edwards_bench: steps/s of the sheared Hertz-Mindlin packing here and in LAMMPS, same packing,
// same machine, same run, one core. See docs/lammps.md and bench/run.sh.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/geometry/spatial_order.hpp"
#include "lammps_run.hpp"
#include "packing_cache.hpp"

using namespace edwards;

namespace {

struct shear_config {
  double mu = 0.3;
  double rate = 1e-4;
  double dt = 0.02;
  double skin = 0.2;
};

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct edwards_timing {
  double seconds = 0.0;
  double cpu_seconds = 0.0;
  double contacts_per_grain = 0.0;
  double pairs_per_grain = 0.0;
  std::uint64_t builds = 0;
  std::uint64_t fingerprint = 0;  // FNV-1a of the final x, v, w bits: detects any change of results
};

std::uint64_t fingerprint(const particle_state& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const coords* c : {&s.x, &s.v, &s.w}) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(c->data());
    for (Eigen::Index k = 0; k < c->size() * static_cast<Eigen::Index>(sizeof(double)); ++k)
      h = (h ^ bytes[k]) * 1099511628211ULL;
  }
  return h;
}

// The decks' physics: hertz/material E = 2.4, nu = 0.2 (G = 1), viscoelastic eta_n = 0.5,
// tangential damping ratio 1.0, Mindlin + Coulomb mu. The shear starts from the linear profile.
edwards_timing run_edwards(const packing& pk, const shear_config& c, long steps) {
  contact_parameters cp;
  cp.friction = c.mu;
  cp.damping = "viscoelastic";
  cp.eta_n = 0.5;
  cp.tangential_ratio = 1.0;
  return with_contact_law(cp, [&](auto law) {
    using field_t = pair_force_field<decltype(law)>;
    const lees_edwards_box box(pk.box.length(), c.rate, 0.0);
    particle_state s = pk.state;
    for (Eigen::Index i = 0; i < s.n(); ++i) s.v(1, i) = box.streaming_velocity(s.x(2, i));
    dem_dynamics<field_t> md(std::move(s), box, field_t(law, c.skin), c.dt);
    const auto builds0 = md.field().list().build_count();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_seconds();
    for (long k = 0; k < steps; ++k) md.step();
    const double cpu = thread_cpu_seconds() - c0;
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = static_cast<double>(md.state().size());
    return edwards_timing{sec, cpu, 2.0 * static_cast<double>(md.totals().contacts) / n,
                          static_cast<double>(md.field().list().pair_count()) / n,
                          md.field().list().build_count() - builds0, fingerprint(md.state())};
  });
}

struct row {
  int grains;
  std::string engine;
  long steps;
  double best_seconds;      // wall clock
  double worst_seconds;
  double best_cpu_seconds;  // CPU time actually received (robust on a busy machine)
  double ratio;             // edwards / this engine (steps/s, wall), 0 for the edwards row
  double cpu_ratio;         // the same from CPU times
};

std::string markdown(const std::vector<row>& rows, const std::string& notes) {
  std::string out = "| grains | engine | steps | steps/s | atom-steps/s | edwards/this | edwards/this (CPU time) | spread |\n";
  out += "| ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& r : rows) {
    const double sps = static_cast<double>(r.steps) / r.best_seconds;
    out += fmt::format("| {} | {} | {} | {:.0f} | {:.3g} M | {} | {} | {:.0f}% |\n", r.grains, r.engine, r.steps, sps,
                       sps * r.grains * 1e-6, r.ratio > 0 ? fmt::format("{:.2f}", r.ratio) : "-",
                       r.cpu_ratio > 0 ? fmt::format("{:.2f}", r.cpu_ratio) : "-",
                       100.0 * (r.worst_seconds / r.best_seconds - 1.0));
  }
  return out + notes;
}

std::string csv(const std::vector<row>& rows) {
  std::string out = "grains,engine,steps,best_seconds,worst_seconds,best_cpu_seconds,steps_per_s,atom_steps_per_s,"
                    "edwards_over_this,edwards_over_this_cpu\n";
  for (const auto& r : rows) {
    const double sps = static_cast<double>(r.steps) / r.best_seconds;
    out += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{:.4g}\n", r.grains, r.engine, r.steps,
                       r.best_seconds, r.worst_seconds, r.best_cpu_seconds, sps, sps * r.grains, r.ratio, r.cpu_ratio);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"edwards_bench: steps/s of the sheared packing in edwards and in LAMMPS (one core)"};
  std::vector<int> sizes{200, 10648};
  std::vector<long> steps{20000, 1000};
  int repeats = 3;
  shear_config cfg;
  std::string cache = "bench-cache";
  std::string out = "bench-results";
  std::string lmp = "lmp";
  std::string decks = EDWARDS_BENCH_DECKS;
  double large_fraction = 0.0;
  bool no_lammps = false;
  bool no_sort = false;
  app.add_option("--sizes", sizes, "grain counts")->capture_default_str();
  app.add_option("--steps", steps, "steps per run, one per size")->capture_default_str();
  app.add_option("--repeats", repeats, "interleaved repeats; the best is reported")->capture_default_str();
  app.add_option("--mu", cfg.mu, "friction")->capture_default_str();
  app.add_option("--rate", cfg.rate, "shear rate")->capture_default_str();
  app.add_option("--dt", cfg.dt, "time step")->capture_default_str();
  app.add_option("--skin", cfg.skin, "neighbour-list skin of edwards")->capture_default_str();
  app.add_option("--cache", cache, "directory of cached packings and LAMMPS runs")->capture_default_str();
  app.add_option("--out", out, "results prefix: <out>.md and <out>.csv")->capture_default_str();
  app.add_option("--lmp", lmp, "LAMMPS binary")->capture_default_str();
  app.add_option("--decks", decks, "directory with shear-granular.in and shear-hertz-history.in")->capture_default_str();
  app.add_option("--large-fraction-packing", large_fraction,
                 "prepare packings above 1000 grains by compression to this volume fraction (0: 10 MPa servo)")
      ->capture_default_str();
  app.add_flag("--no-lammps", no_lammps, "time edwards only");
  app.add_flag("--no-sort", no_sort,
               "keep the packing's grain order (default: edwards::spatial_order before the run, for both engines)");
  CLI11_PARSE(app, argc, argv);
  if (steps.size() != sizes.size()) {
    fmt::print(stderr, "edwards_bench: --steps needs one value per size ({} sizes, {} step counts)\n", sizes.size(),
               steps.size());
    return 2;
  }
  if (!no_lammps && !bench::lammps_available(lmp)) {
    fmt::print(stderr, "edwards_bench: '{}' not found; timing edwards only\n", lmp);
    no_lammps = true;
  }

  std::vector<row> rows;
  std::string notes = fmt::format("\nmu = {}, shear rate {}, dt = {}, edwards skin {}, grains {}, best of {} interleaved repeats; "
                                  "spread = worst/best - 1 (wall clock). CPU-time ratios use LAMMPS' \"% CPU use\" and this thread's CPU "
                                  "clock, which a busy machine disturbs less.\n",
                                  cfg.mu, cfg.rate, cfg.dt, cfg.skin,
                                  no_sort ? "in the packing's order" : "in spatial_order", repeats);
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    bench::packing_recipe recipe = bench::recipe_for(sizes[k]);
    if (sizes[k] > 1000) recipe.fraction = large_fraction;
    packing pk = bench::load_or_prepare(recipe, cache);
    // Grains close in space close in memory (LAMMPS also sorts its atoms, every 1000 steps).
    if (!no_sort) reorder(pk.state, spatial_order(pk.state.x, pk.box, 2.0 * pk.state.max_radius() + cfg.skin));
    // The LAMMPS input: the same packing, on the same linear profile.
    particle_state s = pk.state;
    const lees_edwards_box box(pk.box.length(), cfg.rate, 0.0);
    for (Eigen::Index i = 0; i < s.n(); ++i) s.v(1, i) = box.streaming_velocity(s.x(2, i));
    const auto data = (std::filesystem::path(cache) / fmt::format("shear-{}.data", sizes[k])).string();
    bench::write_data(data, s, box, "edwards_bench shear start");

    const std::vector<std::string> styles{"shear-granular.in", "shear-hertz-history.in"};
    const std::vector<std::string> names{"lammps granular", "lammps gran/hertz/history"};
    std::vector<double> best(3, 1e300), worst(3, 0.0), best_cpu(3, 1e300);
    edwards_timing last{};
    for (int rep = 0; rep < repeats; ++rep) {
      last = run_edwards(pk, cfg, steps[k]);
      best[0] = std::min(best[0], last.seconds);
      worst[0] = std::max(worst[0], last.seconds);
      best_cpu[0] = std::min(best_cpu[0], last.cpu_seconds);
      fmt::print(stderr, "bench: N={} rep {} edwards {:.3f} s, CPU {:.3f} s (state fingerprint {:016x})\n", sizes[k],
                 rep, last.seconds, last.cpu_seconds, last.fingerprint);
      if (no_lammps) continue;
      for (std::size_t e = 0; e < styles.size(); ++e) {
        bench::lammps_run r;
        r.lmp = lmp;
        r.deck = (std::filesystem::path(decks) / styles[e]).string();
        r.data = data;
        r.mu = cfg.mu;
        r.steps = steps[k];
        r.work_dir = (std::filesystem::path(cache) / fmt::format("lmp-{}-{}", sizes[k], e)).string();
        const auto t = bench::run_lammps(r);
        best[e + 1] = std::min(best[e + 1], t.loop_seconds);
        worst[e + 1] = std::max(worst[e + 1], t.loop_seconds);
        best_cpu[e + 1] = std::min(best_cpu[e + 1], t.loop_seconds * t.cpu_fraction);
        fmt::print(stderr, "bench: N={} rep {} {} {:.3f} s, CPU {:.3f} s\n", sizes[k], rep, names[e], t.loop_seconds,
                   t.loop_seconds * t.cpu_fraction);
      }
    }
    rows.push_back({sizes[k], "edwards", steps[k], best[0], worst[0], best_cpu[0], 0.0, 0.0});
    if (!no_lammps)
      for (std::size_t e = 0; e < styles.size(); ++e)
        rows.push_back({sizes[k], names[e], steps[k], best[e + 1], worst[e + 1], best_cpu[e + 1], best[e + 1] / best[0],
                        best_cpu[e + 1] / best_cpu[0]});
    notes += fmt::format("N = {} ({}): phi {:.4f}, pressure {:.3e}; edwards: {:.2f} contacts and {:.2f} listed pairs per grain "
                         "at the end, {} list builds.\n",
                         sizes[k],
                         recipe.replicas > 1 ? fmt::format("{} grains prepared, replicated {}^3", recipe.grains, recipe.replicas)
                                             : std::string("prepared directly"),
                         pk.report.fraction, pk.report.pressure, last.contacts_per_grain,
                         last.pairs_per_grain, last.builds);
  }
  const std::string md = markdown(rows, notes);
  fmt::print("{}", md);
  std::ofstream(out + ".md") << md;
  std::ofstream(out + ".csv") << csv(rows);
  fmt::print(stderr, "bench: wrote {}.md and {}.csv\n", out, out);
  return 0;
}
