// `edwards reproduce`: the whole of Makse & Kurchan (2002) from built-in defaults: packing,
// frictionless shear with four forces, frictional shear with two, Edwards annealing, the rate
// sweep (the quasi-static plateau), figures, report.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "edwards/core/units.hpp"
#include "edwards/core/version.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/summary.hpp"
#include "figures.hpp"
#include "registry.hpp"
#include "subprocess.hpp"

namespace {

struct reproduce_options {
  bool quick = false;
  std::string dir = ".";
  std::uint64_t seed = 1;
  int jobs = 2;
  int grains = 200;
};

// Stage lengths. The frictionless fdt stage carries the question of the paper (one T_dyn for both
// species), so it gets independent trajectories run on both cores (pooled, errors over
// trajectories; docs/tutorial.md, "Statistics"), each with a transient of one strain: the error
// test (tests/experiments_fdt/test_fdt_errors.cpp) found trajectories from one packing still
// correlated after 0.3 strain. The frictional stage runs beside it as one trajectory.
struct fdt_stage {
  int origins, lags, trajectories;
  double window, transient;
  std::vector<std::string> forces;
};

// The quasi-static plateau (issue 11, item 5): T_dyn and T_kin against the shear rate, one
// `edwards sweep` of frictionless fdt points on the run's packing, rates given in the paper's units.
struct sweep_stage {
  std::vector<double> rates_paper;  // the paper's rate is 1e-4 (5.8e-5 in R1 units)
  int origins, lags, trajectories;
  double window, transient;
  std::string force;                // reduced units
};

struct stage_plan {
  fdt_stage frictionless, frictional;
  sweep_stage rate_sweep;
  std::string anneal_scale;
  std::vector<std::string> population;  // options of the population stage
  std::vector<std::string> exchange;    // options of the replica-exchange stage (an `edwards population` too)
  double frictional_servo_strain = 2.0;   // strain of the frictional packing's sheared servo
};

// Forces (reduced units, R_u = R1). The paper's 1.7e-5 and 2.6e-5 are in its own units, which
// docs/units.md infers to be R_u = R1 + R2: they are 5.0e-5 and 7.6e-5 here, 5-8 % of the mean
// contact force (9.5e-4). Their twin response is resolved only with many origins; the first
// force, 1e-4 (10 %, still inside linear response: the drift f sqrt(B) over a window stays below
// T_dyn / 3), is the best resolved and is the anneal's T_dyn (it reads f0). Quick: 1e-4 alone,
// 4 trajectories x 8 origins of 0.3 strain (~1.5 M steps, ~50-60 s on 2 cores). Full: three
// forces, 8 trajectories x 16 origins of 0.5 strain (~17 M steps). The frictional stage runs
// beside it: 20 origins of one strain (3.9 M frictional steps; with 30 it took 14 min and held
// the fdt part of the full run beyond 12 minutes on 2 cores), on the frictional packing (10 MPa
// during shear), at 2e-4 and 1e-4: they agree (12 origins: 1.34e-4 +- 0.39e-4 and 1.44e-4 +-
// 0.66e-4, large grains), while 6e-4 (chosen for the 140 MPa packing of before) gave twice that,
// out of linear response.
stage_plan plan(bool quick) {
  // Population: the curve's branches leave from the melt (T* = T_aux = 1e-3, both starts melted),
  // T* from T_dyn / 100 to 100 T_dyn, as independent annealing runs (no reweighting): at the
  // paper's A the structure is frozen and T* selects nothing, and population annealing's weights
  // degenerate to one family across the freeze-out, which leaves no error bar (docs/tutorial.md
  // 4b, "From the melt"). The paper's protocol itself runs in stage 4 (anneal). Full: 16
  // replicas per start, 7 points (1.2e7 replica-steps; 24 took 13.8 min of a full run on a shared
  // machine: 16 leave time for the replica exchange, stage 6); quick: 8 replicas, every stage at
  // 0.05 of its default length (4.9e5 replica-steps: a smoke run).
  const std::vector<std::string> population_common{"--curve-from", "melt", "--no-reweight", "--no-paper-paths",
                                                   "--curve-span", "100"};
  std::vector<std::string> population_quick{"--replicas", "8", "--scale", "0.05", "--curve-points", "6",
                                            "--bootstrap", "100"};
  std::vector<std::string> population_full{"--replicas", "16", "--equilibrate-steps", "20000", "--path-steps", "10000",
                                           "--t-aux-ramp-steps", "40000", "--hold-end-steps", "2000",
                                           "--quench-steps", "5000", "--curve-points", "7"};
  population_quick.insert(population_quick.end(), population_common.begin(), population_common.end());
  population_full.insert(population_full.end(), population_common.begin(), population_common.end());
  // Rate sweep (paper units 3e-5 to 1e-3 around its 1e-4): the cost of a point is proportional to
  // 1 / rate (windows are in strain), so the slowest rate is 70 % of it; the sweep runs its points
  // one at a time, each point's trajectories on both cores. f = 1e-4 as the frictionless stage's
  // first force (linear response: the drift f sqrt(B) per window stays below T_dyn / 3 at every
  // rate, B per strain being about the same). Quick: a smoke run (3 rates, one trajectory of 3
  // origins of 0.05 strain, ~0.1 M steps, 18 s at load 10): the pipeline and T_kin, not T_dyn.
  // Full: 4 trajectories x 4 origins of 0.4 strain (7.8 M steps, 46 % of the frictionless stage's
  // 17 M on twice its threads: ~3 min at that stage's speed; measured 126 s of CPU, 5.6 min wall
  // at load 9). Errors 20-30 % on the small grains' T_dyn, more on the large (docs/tutorial.md 3b).
  const sweep_stage sweep_quick{{1e-4, 3e-4, 1e-3}, 3, 20, 1, 0.05, 0.05, "1e-4"};
  const sweep_stage sweep_full{{3e-5, 1e-4, 3e-4, 1e-3}, 4, 50, 4, 0.4, 0.5, "1e-4"};
  // Replica exchange over blocked states (docs/tutorial.md 4c): the same levels T_dyn / 100 ..
  // 100 T_dyn, ladders of random configurations and of the shear's frames; its cost is FIRE from
  // every trial x0 (6,000-11,000 steps each at 10 MPa). Quick: 3 ladders of 3 levels, 6 sweeps (a
  // smoke run of ~110 trials, ~10 s). Full: 8 ladders of 6 levels, 60 sweeps (5,800 trials, ~4.6e7
  // FIRE steps; 6 ladders x 40 sweeps took 243 s of a 999-s full run on the idle machine).
  const std::vector<std::string> exchange_common{"--no-paper-paths", "--curve-span", "100", "--no-hessian",
                                                 "--exchange-step", "0.02"};
  std::vector<std::string> exchange_quick{"--replicas", "3", "--curve-points", "3", "--exchange-sweeps", "6",
                                          "--shear-frames", "8", "--bootstrap", "100"};
  std::vector<std::string> exchange_full{"--replicas", "8", "--curve-points", "6", "--exchange-sweeps", "60"};
  exchange_quick.insert(exchange_quick.end(), exchange_common.begin(), exchange_common.end());
  exchange_full.insert(exchange_full.end(), exchange_common.begin(), exchange_common.end());
  if (quick)
    return {{8, 50, 4, 0.3, 1.0, {"1e-4"}}, {6, 50, 1, 0.3, 0.2, {"2e-4", "1e-4"}}, sweep_quick, "0.15",
            population_quick, exchange_quick};
  return {{16, 100, 8, 0.5, 1.0, {"1e-4", "5e-5", "7.6e-5"}}, {20, 100, 1, 1.0, 1.0, {"2e-4", "1e-4"}}, sweep_full,
          "1", population_full, exchange_full};
}

// Runs the rate sweep as a child (`edwards sweep`, its points one at a time with all threads:
// the slowest rate dominates, so trajectories in parallel balance the cores better than points
// in parallel) into <dir>/rate_sweep/ and draws rate_sweep.png. A failed point is kept as a row
// with its status (exit 1 of sweep); any other failure stops the run like the other stages.
void run_rate_sweep(const sweep_stage& st, const std::string& packing, const std::string& dir, const std::string& log,
                    std::uint64_t seed, const std::string& figure) {
  std::vector<edwards::cli::child> c(1);
  c[0].args = {"sweep", "--parameter", "rate", "-i", packing, "-d", dir, "-j", "1", "--no-figures", "--twin",
               "--control-variate", "--trajectories", std::to_string(st.trajectories), "--origins",
               std::to_string(st.origins), "--lags", std::to_string(st.lags), "--window-strain",
               fmt::format("{}", st.window), "--transient-strain", fmt::format("{}", st.transient), "-f", st.force,
               "--seed", std::to_string(seed), "--values"};
  // Reduced rates in the command (the sweep's table gives both); converted here once.
  for (double r : st.rates_paper)
    c[0].args.push_back(fmt::format(
        "{}", edwards::unit_system::convert(r, "rate", edwards::unit_system::paper(), edwards::unit_system{})));
  c[0].log = log;
  if (const int rc = edwards::cli::run_all(c, 1)[0]; rc != 0 && rc != 1)
    throw std::runtime_error(fmt::format("stage `edwards {}` failed with exit code {}; see {}",
                                         fmt::join(c[0].args, " "), rc, log));
  edwards::cli::run_script("plot_sweep", {(std::filesystem::path(dir) / "sweep.h5").string(), "--out", figure});
}

// summary.json's `rate_sweep`: one entry per rate, from the sweep's table (sweep.h5; the same
// numbers as sweep.summary.json, embedded whole under /stages/rate_sweep).
void write_rate_sweep(edwards::summary_writer& w, const std::string& h5) {
  namespace io = edwards::io;
  const auto col = [&](const std::string& name) { return io::read_dataset(h5, "/sweep/" + name); };
  const auto species_text = std::get<std::string>(io::read_attribute(h5, "/parameters", "species"));
  std::vector<std::string> species;
  for (std::size_t a = 0, b = 0; a < species_text.size(); a = b + 1) {
    b = species_text.find(' ', a);
    if (b == std::string::npos) b = species_text.size();
    if (b > a) species.push_back(species_text.substr(a, b - a));
  }
  const auto rate = col("value");
  const auto rate_paper = col("value_paper");
  const double force = std::stod(std::get<std::string>(io::read_attribute(h5, "/parameters", "forces")));
  const double mpa = edwards::unit_system{}.pressure_pa() / 1e6;
  for (Eigen::Index k = 0; k < rate.size(); ++k) {
    const std::string at = fmt::format("/rate_sweep/{}", k);
    w.number(at + "/rate", rate(k)).number(at + "/rate_paper_units", rate_paper(k));
    w.text(at + "/status", std::get<std::string>(io::read_attribute(h5, fmt::format("/sweep/points/{:02d}", k), "status")));
    w.quantity(at + "/force", force, std::numeric_limits<double>::quiet_NaN(), "force");
    for (const auto& sp : species) {
      w.quantity_in(at + "/t_dyn", sp, col("T_dyn_" + sp)(k), col("T_dyn_" + sp + "_error")(k), "temperature");
      w.quantity_in(at + "/t_kin_x", sp, col("T_kin_x_" + sp)(k), col("T_kin_x_" + sp + "_error")(k), "temperature");
    }
    if (species.size() >= 2) w.value_error(at + "/species_ratio", col("species_ratio")(k), col("species_ratio_error")(k));
    w.value_error(at + "/pressure_during_shear_mpa", col("pressure")(k) * mpa, col("pressure_error")(k) * mpa);
    w.quantity(at + "/energy_shear", col("energy_mean")(k), col("energy_mean_error")(k), "energy");
    w.integer(at + "/origins", static_cast<std::int64_t>(col("origins")(k)));
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const edwards::cli::registrar reproduce{{"reproduce", 50, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<reproduce_options>();
  auto* sub = app.add_subcommand("reproduce", "run the paper's whole experiment and write a report with figures");
  sub->add_flag("--quick", opt->quick, "short stages (under 2 minutes on 2 cores): a smoke run of everything");
  sub->add_option("-d,--output-dir", opt->dir, "directory for every stage's file, the figures, summary.json and the report")
      ->capture_default_str();
  sub->add_option("--seed", opt->seed, "seed of the packing and of the response signs")->capture_default_str();
  sub->add_option("-j,--jobs", opt->jobs, "stages run in parallel (independent ones)")->capture_default_str()
      ->check(CLI::Range(1, 64));
  sub->add_option("--grains", opt->grains, "grains in the packing")->capture_default_str()->check(CLI::Range(8, 100000));
  return [opt] {
    namespace fs = std::filesystem;
    fs::create_directories(opt->dir);
    const auto at = [&](const std::string& name) { return (fs::path(opt->dir) / name).string(); };
    const auto p = plan(opt->quick);
    const auto total0 = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, double>> timings;

    // 1. Packings, in-process: frictionless for the frictionless shear and the Edwards stages, and
    // frictional (mu = 0.3) for the frictional shear, compressed with friction on and its volume
    // found by the sheared servo so that its pressure *during* shear is the target (at the
    // frictionless packing's volume a frictional shear holds 140 MPa; a frictional packing
    // prepared at rest at 10 MPa falls to 0.08 MPa once sheared: docs/tutorial.md, "Friction").
    auto t0 = std::chrono::steady_clock::now();
    const auto make_packing = [&](const std::string& file, const edwards::packing_parameters& pp) {
      const auto pk = edwards::prepare_packing(pp);
      auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                              edwards::cli::command_line().argv, "pack");
      meta.seed = opt->seed;
      edwards::record_packing(meta, pp, pk.report);
      edwards::io::write_snapshot(at(file), pk.state, pk.box, 0, 0.0, meta);
      edwards::write_packing_summary(at(file), pk.report, meta);
      if (!pk.report.converged)
        throw std::runtime_error(fmt::format("stage packing: {} did not converge in {} steps", file, pp.max_steps));
    };
    edwards::packing_parameters pp;
    pp.grains = opt->grains;
    pp.seed = opt->seed;
    fmt::print(stderr, "reproduce: 1/7 packings ({} grains at {:.3g} G, frictionless and mu = 0.3)\n", pp.grains,
               pp.target_pressure);
    make_packing("packing.h5", pp);
    edwards::packing_parameters frictional = pp;
    frictional.contact.friction = 0.3;
    frictional.shear_servo_strain = p.frictional_servo_strain;
    make_packing("packing_frictional.h5", frictional);
    timings.emplace_back("packings", seconds_since(t0));

    // 2 and 3. The two shear experiments, in parallel.
    const auto fdt_args = [&](const std::string& in, const std::string& out, const fdt_stage& st, const char* mu) {
      std::vector<std::string> a{"fdt", "-i", at(in), "-o", at(out), "--origins", std::to_string(st.origins),
                                 "--lags", std::to_string(st.lags), "--window-strain", fmt::format("{}", st.window),
                                 "--transient-strain", fmt::format("{}", st.transient), "--twin", "--control-variate",
                                 "--trajectories", std::to_string(st.trajectories), "--seed", std::to_string(opt->seed),
                                 "--progress-seconds", "30", "--mu", mu, "-f"};
      a.insert(a.end(), st.forces.begin(), st.forces.end());
      return a;
    };
    std::vector<edwards::cli::child> shear(2);
    // Forces: plan() above; docs/tutorial.md, "Choosing f".
    shear[0].args = fdt_args("packing.h5", "fdt_frictionless.h5", p.frictionless, "0");
    shear[0].log = at("fdt_frictionless.log");
    shear[1].args = fdt_args("packing_frictional.h5", "fdt_frictional.h5", p.frictional, "0.3");
    shear[1].log = at("fdt_frictional.log");
    fmt::print(stderr,
               "reproduce: 2-3/7 frictionless shear ({} trajectories x {} origins, window {} strain) and frictional "
               "shear ({} origins), logs in {}\n",
               p.frictionless.trajectories, p.frictionless.origins, p.frictionless.window, p.frictional.origins, opt->dir);
    t0 = std::chrono::steady_clock::now();
    std::vector<double> shear_seconds(2, 0.0);
    {
      const auto codes = edwards::cli::run_all(shear, opt->jobs);
      for (std::size_t k = 0; k < codes.size(); ++k)
        if (codes[k] != 0)
          throw std::runtime_error(fmt::format("stage `edwards {}` failed with exit code {}; see {}",
                                               fmt::join(shear[k].args, " "), codes[k], shear[k].log));
    }
    timings.emplace_back("shear (frictionless and frictional, in parallel)", seconds_since(t0));

    // 4. Edwards annealing at the frictionless packing's volume, T* endpoints from its T_dyn.
    t0 = std::chrono::steady_clock::now();
    fmt::print(stderr, "reproduce: 4/7 Edwards annealing (one trajectory, the paper's protocol)\n");
    std::vector<edwards::cli::child> anneal(1);
    anneal[0].args = {"anneal", "-i", at("fdt_frictionless.h5"), "-o", at("anneal.h5"), "--scale", p.anneal_scale,
                      "--seed", std::to_string(opt->seed)};
    anneal[0].log = at("anneal.log");
    if (const int rc = edwards::cli::run_all(anneal, 1)[0]; rc != 0)
      throw std::runtime_error(fmt::format("stage `edwards {}` failed with exit code {}; see {}",
                                           fmt::join(anneal[0].args, " "), rc, anneal[0].log));
    timings.emplace_back("Edwards annealing", seconds_since(t0));

    // 5. Edwards' measure by population annealing, from a random and from the sheared start.
    t0 = std::chrono::steady_clock::now();
    fmt::print(stderr, "reproduce: 5/7 population annealing of the auxiliary model (random and sheared starts)\n");
    std::vector<edwards::cli::child> population(1);
    population[0].args = {"population", "-i", at("fdt_frictionless.h5"), "-o", at("population.h5"), "--seed",
                          std::to_string(opt->seed), "--progress-seconds", "30"};
    population[0].args.insert(population[0].args.end(), p.population.begin(), p.population.end());
    population[0].log = at("population.log");
    if (const int rc = edwards::cli::run_all(population, 1)[0]; rc != 0)
      throw std::runtime_error(fmt::format("stage `edwards {}` failed with exit code {}; see {}",
                                           fmt::join(population[0].args, " "), rc, population[0].log));
    timings.emplace_back("Edwards measure (population annealing)", seconds_since(t0));

    // 6. Edwards' measure by replica exchange over blocked states, the second sampler.
    t0 = std::chrono::steady_clock::now();
    fmt::print(stderr, "reproduce: 6/7 replica exchange over blocked states (random and sheared starts)\n");
    std::vector<edwards::cli::child> exchange(1);
    exchange[0].args = {"population", "-i", at("fdt_frictionless.h5"), "-o", at("exchange.h5"), "--seed",
                        std::to_string(opt->seed), "--progress-seconds", "30"};
    exchange[0].args.insert(exchange[0].args.end(), p.exchange.begin(), p.exchange.end());
    exchange[0].log = at("exchange.log");
    if (const int rc = edwards::cli::run_all(exchange, 1)[0]; rc != 0)
      throw std::runtime_error(fmt::format("stage `edwards {}` failed with exit code {}; see {}",
                                           fmt::join(exchange[0].args, " "), rc, exchange[0].log));
    timings.emplace_back("Edwards measure (replica exchange)", seconds_since(t0));

    // 7. The quasi-static plateau: T_dyn and T_kin against the shear rate.
    t0 = std::chrono::steady_clock::now();
    fmt::print(stderr, "reproduce: 7/7 rate sweep ({} rates, paper units {}; {} trajectories x {} origins of {} strain)\n",
               p.rate_sweep.rates_paper.size(), fmt::join(p.rate_sweep.rates_paper, ", "), p.rate_sweep.trajectories,
               p.rate_sweep.origins, p.rate_sweep.window);
    run_rate_sweep(p.rate_sweep, at("packing.h5"), at("rate_sweep"), at("rate_sweep.log"), opt->seed,
                   at("rate_sweep.png"));
    timings.emplace_back("rate sweep (quasi-static plateau)", seconds_since(t0));

    // Figures and report, from the files alone.
    t0 = std::chrono::steady_clock::now();
    edwards::cli::draw_figures("fdt", at("fdt_frictionless.h5"));
    edwards::cli::draw_figures("fdt", at("fdt_frictional.h5"));
    edwards::cli::draw_figures("anneal", at("anneal.h5"));
    edwards::cli::draw_figures("population", at("population.h5"));
    edwards::cli::draw_figures("population", at("exchange.h5"));
    timings.emplace_back("figures", seconds_since(t0));
    timings.emplace_back("total", seconds_since(total0));
    {
      std::ofstream js(at("timings.json"));
      js << "{\n  \"code_version\": \"" << edwards::code_version << "\",\n  \"quick\": " << (opt->quick ? "true" : "false")
         << ",\n  \"seed\": " << opt->seed << ",\n  \"stages\": [\n";
      for (std::size_t k = 0; k < timings.size(); ++k)
        js << fmt::format("    {{\"stage\": \"{}\", \"seconds\": {:.2f}}}{}\n", timings[k].first, timings[k].second,
                          k + 1 < timings.size() ? "," : "");
      js << "  ]\n}\n";
    }
    // summary.json: the whole run, every stage's summary embedded; the report is rendered from it.
    {
      auto rm = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "reproduce");
      rm.seed = opt->seed;
      rm.set("quick", static_cast<std::int64_t>(opt->quick)).set("grains", static_cast<std::int64_t>(opt->grains));
      rm.set("jobs", static_cast<std::int64_t>(opt->jobs)).set("output_dir", opt->dir);
      edwards::summary_writer w(rm);
      w.flag("/quick", opt->quick);
      for (const auto& [stage, file] : std::vector<std::pair<std::string, std::string>>{
               {"packing", "packing.h5"}, {"packing_frictional", "packing_frictional.h5"}, {"fdt_frictionless", "fdt_frictionless.h5"},
               {"fdt_frictional", "fdt_frictional.h5"}, {"anneal", "anneal.h5"}, {"population", "population.h5"},
               {"exchange", "exchange.h5"}}) {
        w.embed("/stages/" + stage, edwards::summary_path(at(file)));
        w.text("/stages/" + stage + "/output", file);
      }
      w.embed("/stages/rate_sweep", at("rate_sweep/sweep.summary.json"));
      w.text("/stages/rate_sweep/output", "rate_sweep/sweep.h5");
      write_rate_sweep(w, at("rate_sweep/sweep.h5"));
      for (std::size_t k = 0; k < timings.size(); ++k)
        w.text(fmt::format("/timings/{}/stage", k), timings[k].first).number(fmt::format("/timings/{}/seconds", k),
                                                                              timings[k].second);
      w.write(at("summary.json"));
    }
    const bool ok = edwards::cli::run_script("report", {opt->dir});
    for (const auto& [stage, s] : timings) fmt::print("  {:<50} {:8.1f} s\n", stage, s);
    fmt::print("report: {} and {}\n", at("report.md"), at("report.html"));
    return ok ? 0 : 4;
  };
}}};

}  // namespace
