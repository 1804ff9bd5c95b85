// edwards_bench: steps/s of the sheared Hertz-Mindlin packing here and in LAMMPS, same packing,
// same machine, same run; the speed-up on threads, a per-phase profile, the cost per atom-step
// from 10^3 to 10^6 grains and the memory per grain. See docs/performance.md and bench/run.sh.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <vector>

#include "edwards/core/parallel.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/geometry/spatial_order.hpp"
#include "edwards_run.hpp"
#include "lammps_run.hpp"
#include "packing_cache.hpp"

using namespace edwards;
using bench::edwards_timing;
using bench::shear_config;

namespace {

struct row {
  int grains;
  std::string engine;
  long steps;
  double best_seconds;      // wall clock
  double worst_seconds;
  double best_cpu_seconds;  // CPU time actually received (robust on a busy machine)
  double ratio;             // edwards (one thread) / this engine (steps/s, wall), 0 for that row
  double cpu_ratio;         // the same from CPU times
};

std::string markdown(const std::vector<row>& rows) {
  std::string out = "| grains | engine | steps | steps/s | atom-steps/s | edwards/this | edwards/this (CPU time) | spread |\n";
  out += "| ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& r : rows) {
    const double sps = static_cast<double>(r.steps) / r.best_seconds;
    out += fmt::format("| {} | {} | {} | {:.0f} | {:.3g} M | {} | {} | {:.0f}% |\n", r.grains, r.engine, r.steps, sps,
                       sps * r.grains * 1e-6, r.ratio > 0 ? fmt::format("{:.2f}", r.ratio) : "-",
                       r.cpu_ratio > 0 ? fmt::format("{:.2f}", r.cpu_ratio) : "-",
                       100.0 * (r.worst_seconds / r.best_seconds - 1.0));
  }
  return out;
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

std::string profile_table(const std::vector<std::pair<int, bench::phase_profile>>& profiles) {
  std::string out =
      "\n### Per-phase profile (one thread, wall ms per step; sample and frame: ms each and in force steps)\n\n"
      "| grains | pair loop | list | integrator | step | observables sample | = steps | H5MD frame | = steps |\n"
      "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& [n, p] : profiles) {
    const double step = p.pairs + p.list + p.integrator;
    out += fmt::format("| {} | {:.3f} ({:.0f}%) | {:.3f} ({:.0f}%) | {:.3f} ({:.0f}%) | {:.3f} | {:.3f} | {:.2f} | {:.3f} | {:.2f} |\n",
                       n, 1e3 * p.pairs, 100 * p.pairs / step, 1e3 * p.list, 100 * p.list / step, 1e3 * p.integrator,
                       100 * p.integrator / step, 1e3 * step, 1e3 * p.sample, p.sample / step, 1e3 * p.frame,
                       p.frame / step);
  }
  return out;
}

// Best of `repeats` of `runs` independent runs side by side on `runs` threads (parallel_for).
double independent_runs_seconds(const packing& pk, const shear_config& cfg, long steps, unsigned runs, int repeats) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    parallel_for(runs, runs, [&](std::size_t) { (void)bench::run_edwards(pk, cfg, steps, 1); });
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// Cores this process actually receives with T busy threads (pure arithmetic, ~0.3 s of CPU each):
// its CPU time over the wall time. On a shared machine below T means a thread speed-up cannot
// show, whatever the code does.
double cores_received(unsigned threads) {
  timespec c0{}, c1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> sink(threads * 8, 0.0);
  parallel_for(threads, threads, [&](std::size_t t) {
    double x = 0.0;
    for (long k = 0; k < 300000000L; ++k) x += 1e-9;
    sink[8 * t] = x;
  });
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
  return sink[0] > 0.0 ? cpu / wall : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"edwards_bench: steps/s of the sheared packing in edwards and in LAMMPS (one core), threads, "
               "phases, scaling"};
  std::vector<int> sizes{200, 10648};
  std::vector<long> steps{20000, 1000};
  std::vector<unsigned> threads{1, 2};
  std::vector<int> scaling{1331, 10648, 35937, 85184, 970299};
  double scaling_atom_steps = 2e7;
  int repeats = 3;
  shear_config cfg;
  std::string cache = "bench-cache";
  std::string out = "bench-results";
  std::string lmp = "lmp";
  std::string decks = EDWARDS_BENCH_DECKS;
  double large_fraction = 0.0;
  bool no_lammps = false;
  bool no_sort = false;
  app.add_option("--sizes", sizes, "grain counts compared with LAMMPS")->capture_default_str();
  app.add_option("--steps", steps, "steps per run, one per size")->capture_default_str();
  app.add_option("--threads", threads, "thread counts of the edwards runs (the first is the LAMMPS comparison's)")
      ->capture_default_str();
  app.add_option("--scaling", scaling,
                 "grain counts of the cost-per-atom-step scan (1331 c^3: the 1331-grain packing replicated; "
                 "none: --scaling 0)")
      ->capture_default_str();
  app.add_option("--scaling-atom-steps", scaling_atom_steps, "atom-steps per scan run (at least 10 steps)")
      ->capture_default_str();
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
  if (threads.empty() || std::any_of(threads.begin(), threads.end(), [](unsigned t) { return t < 1 || t > 64; })) {
    fmt::print(stderr, "edwards_bench: --threads: each value in [1, 64]\n");
    return 2;
  }
  if (!no_lammps && !bench::lammps_available(lmp)) {
    fmt::print(stderr, "edwards_bench: '{}' not found; timing edwards only\n", lmp);
    no_lammps = true;
  }
  auto sort = [&](packing& pk) {
    // Grains close in space close in memory (LAMMPS also sorts its atoms, every 1000 steps).
    if (!no_sort) reorder(pk.state, spatial_order(pk.state.x, pk.box, 2.0 * pk.state.max_radius() + cfg.skin));
  };

  std::vector<row> rows;
  std::vector<std::pair<int, bench::phase_profile>> profiles;
  std::string thread_notes = "\n### Threads (edwards, same run)\n\n| grains | threads | steps/s | speed-up | same result |\n"
                             "| ---: | ---: | ---: | ---: | --- |\n";
  std::string aux_notes =
      "\n### Auxiliary-model step against the sheared step (one thread, ms per step, same grains)\n\n"
      "| grains | sheared step | auxiliary step (E, E_block, exact gradient, BAOAB) | ratio |\n| ---: | ---: | ---: | ---: |\n";
  std::string notes = fmt::format("\nmu = {}, shear rate {}, dt = {}, edwards skin {}, grains {}, best of {} interleaved repeats; "
                                  "spread = worst/best - 1 (wall clock). CPU-time ratios use LAMMPS' \"% CPU use\" and this process' CPU "
                                  "clock, which a busy machine disturbs less. The edwards/this columns compare edwards on {} thread(s) "
                                  "with LAMMPS on one core.\n",
                                  cfg.mu, cfg.rate, cfg.dt, cfg.skin,
                                  no_sort ? "in the packing's order" : "in spatial_order", repeats, threads[0]);
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    bench::packing_recipe recipe = bench::recipe_for(sizes[k]);
    if (sizes[k] > 1000) recipe.fraction = large_fraction;
    packing pk = bench::load_or_prepare(recipe, cache);
    sort(pk);
    // The LAMMPS input: the same packing, on the same linear profile.
    particle_state s = pk.state;
    const lees_edwards_box box(pk.box.length(), cfg.rate, 0.0);
    for (Eigen::Index i = 0; i < s.n(); ++i) s.v(1, i) = box.streaming_velocity(s.x(2, i));
    const auto data = (std::filesystem::path(cache) / fmt::format("shear-{}.data", sizes[k])).string();
    bench::write_data(data, s, box, "edwards_bench shear start");

    const std::vector<std::string> styles{"shear-granular.in", "shear-hertz-history.in"};
    const std::vector<std::string> names{"lammps granular", "lammps gran/hertz/history"};
    const std::size_t engines = threads.size() + styles.size();
    std::vector<double> best(engines, 1e300), worst(engines, 0.0), best_cpu(engines, 1e300);
    std::vector<edwards_timing> last(threads.size());
    for (int rep = 0; rep < repeats; ++rep) {
      for (std::size_t t = 0; t < threads.size(); ++t) {
        const bool profile = rep == 0 && t == 0;
        const auto e = bench::run_edwards(pk, cfg, steps[k], threads[t], profile ? cache : std::string());
        if (profile || e.seconds < best[t]) {
          const auto keep = profile ? e.per_step : last[t].per_step;
          last[t] = e;
          if (!profile && t == 0) {
            last[t].per_step.sample = keep.sample;
            last[t].per_step.frame = keep.frame;
          }
        }
        best[t] = std::min(best[t], e.seconds);
        worst[t] = std::max(worst[t], e.seconds);
        best_cpu[t] = std::min(best_cpu[t], e.cpu_seconds);
        fmt::print(stderr, "bench: N={} rep {} edwards {} thread(s) {:.3f} s, CPU {:.3f} s (state fingerprint {:016x})\n",
                   sizes[k], rep, threads[t], e.seconds, e.cpu_seconds, e.fingerprint);
      }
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
        const std::size_t at = threads.size() + e;
        best[at] = std::min(best[at], t.loop_seconds);
        worst[at] = std::max(worst[at], t.loop_seconds);
        best_cpu[at] = std::min(best_cpu[at], t.loop_seconds * t.cpu_fraction);
        fmt::print(stderr, "bench: N={} rep {} {} {:.3f} s, CPU {:.3f} s\n", sizes[k], rep, names[e], t.loop_seconds,
                   t.loop_seconds * t.cpu_fraction);
      }
    }
    for (std::size_t t = 0; t < threads.size(); ++t) {
      rows.push_back({sizes[k], fmt::format("edwards, {} thread{}", threads[t], threads[t] > 1 ? "s" : ""), steps[k],
                      best[t], worst[t], best_cpu[t], 0.0, 0.0});
      thread_notes += fmt::format("| {} | {} | {:.0f} | {:.2f} | {} |\n", sizes[k], threads[t],
                                  static_cast<double>(steps[k]) / best[t], best[0] / best[t],
                                  last[t].fingerprint == last[0].fingerprint ? "yes (fingerprint)" : "NO");
    }
    if (!no_lammps)
      for (std::size_t e = 0; e < styles.size(); ++e) {
        const std::size_t at = threads.size() + e;
        rows.push_back({sizes[k], names[e], steps[k], best[at], worst[at], best_cpu[at], best[at] / best[0],
                        best_cpu[at] / best_cpu[0]});
      }
    // Independent runs side by side (replicas, trajectories, sweeps): throughput on T threads.
    if (sizes[k] < 4096)
      for (std::size_t t = 0; t < threads.size(); ++t)
        if (threads[t] > 1) {
          const double sec = independent_runs_seconds(pk, cfg, steps[k], threads[t], repeats);
          thread_notes += fmt::format("| {} | {} independent runs | {:.0f} per run | {:.2f} (throughput) | - |\n", sizes[k],
                                      threads[t], static_cast<double>(steps[k]) / sec,
                                      threads[t] * best[0] / sec);
        }
    profiles.emplace_back(sizes[k], last[0].per_step);
    // The auxiliary model's step against the sheared one, per grain (same packing, one thread).
    {
      const double aux = bench::auxiliary_seconds_per_step(pk, cfg.skin, steps[k]);
      const double sheared = best[0] / static_cast<double>(steps[k]);
      aux_notes += fmt::format("| {} | {:.3f} | {:.3f} | {:.2f} |\n", sizes[k], 1e3 * sheared, 1e3 * aux, aux / sheared);
    }
    notes += fmt::format("N = {} ({}): phi {:.4f}, pressure {:.3e}; edwards: {:.2f} contacts and {:.2f} listed pairs per grain "
                         "at the end, {} list builds, {} blocks in the pair loop.\n",
                         sizes[k],
                         recipe.replicas > 1 ? fmt::format("{} grains prepared, replicated {}^3", recipe.grains, recipe.replicas)
                                             : std::string("prepared directly"),
                         pk.report.fraction, pk.report.pressure, last[0].contacts_per_grain,
                         last[0].pairs_per_grain, last[0].builds,
                         pair_block_count(sizes[k]));
  }

  // Cost per atom-step against N, one thread, and the memory each grain adds.
  std::string scan;
  scaling.erase(std::remove_if(scaling.begin(), scaling.end(), [](int n) { return n <= 0; }), scaling.end());
  if (!scaling.empty()) {
    scan = "\n### Cost per atom-step against N (edwards, one thread, one run each)\n\n"
           "| grains | steps | atom-steps/s | ns per atom-step | relative to the first | resident bytes per grain |\n"
           "| ---: | ---: | ---: | ---: | ---: | ---: |\n";
    double first = 0.0;
    for (const int n : scaling) {
      const auto base = bench::recipe_for(1331);
      int c = 1;
      while (1331 * c * c * c < n) ++c;
      if (1331 * c * c * c != n) {
        fmt::print(stderr, "edwards_bench: --scaling {}: not 1331 c^3; skipped\n", n);
        continue;
      }
      packing pk = bench::replicate(bench::load_or_prepare(base, cache), c);
      sort(pk);
      const long st = std::max(10L, static_cast<long>(scaling_atom_steps / n));
      const auto e = bench::run_edwards(pk, cfg, st, 1);
      const double ns = 1e9 * e.seconds / (static_cast<double>(st) * n);
      if (first == 0.0) first = ns;
      fmt::print(stderr, "bench: scan N={} {} steps {:.3f} s ({:.1f} ns per atom-step, {:.0f} B per grain)\n", n, st,
                 e.seconds, ns, e.bytes_per_grain);
      scan += fmt::format("| {} | {} | {:.3g} M | {:.1f} | {:.2f} | {:.0f} |\n", n, st, 1e3 / ns,
                          ns, ns / first, e.bytes_per_grain);
    }
    scan += "\nResident bytes per grain: growth of the process' resident set over the run (state, list, "
            "histories, block buffers), divided by N; meaningful from 10^5 grains (below, the allocator reuses "
            "freed memory).\n";
  }
  const unsigned most = *std::max_element(threads.begin(), threads.end());
  if (most > 1)
    thread_notes += fmt::format("\nCores received by {} busy threads of pure arithmetic at the end of the run: {:.2f} "
                                "(CPU time / wall time; below {} the machine is shared and no speed-up can show).\n",
                                most, cores_received(most), most);
  const std::string md = markdown(rows) + notes + thread_notes + profile_table(profiles) + aux_notes + scan;
  fmt::print("{}", md);
  std::ofstream(out + ".md") << md;
  std::ofstream(out + ".csv") << csv(rows);
  fmt::print(stderr, "bench: wrote {}.md and {}.csv\n", out, out);
  return 0;
}
