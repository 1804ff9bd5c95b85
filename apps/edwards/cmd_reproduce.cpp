// `edwards reproduce`: the whole of Makse & Kurchan (2002) from built-in defaults: packings,
// frictionless shear with three forces, frictional shear with two, independent packings pooled,
// Edwards annealing beside a long shear for the inherent structures, Edwards' measure by
// population annealing and by replica exchange, the rate sweep (the quasi-static plateau),
// figures, report. The stages' lengths: reproduce_plan.cpp.
#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>
#include <tuple>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "edwards/contact/contact_time.hpp"
#include "edwards/core/units.hpp"
#include "edwards/core/version.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/summary.hpp"
#include "figures.hpp"
#include "registry.hpp"
#include "reproduce_plan.hpp"
#include "subprocess.hpp"

namespace {

using edwards::cli::stage_plan;
using edwards::cli::fdt_stage;
using edwards::cli::sweep_stage;

struct reproduce_options {
  bool quick = false;
  std::string dir = ".";
  std::uint64_t seed = 1;
  int jobs = 2;
  int grains = 200;
  int pooled_packings = 0;  // 0: the plan's (17 full, 4 quick)
};

// Runs a stage's children (at most `jobs` at a time); a failure stops the run, naming the
// command and its log. Exit code 1 of the children listed in `partial` is not a failure: the rate
// sweep's, whose failed points are kept as rows with their status.
void run_stage(std::vector<edwards::cli::child>& children, int jobs, const std::vector<std::size_t>& partial = {}) {
  const auto codes = edwards::cli::run_all(children, jobs);
  for (std::size_t k = 0; k < codes.size(); ++k) {
    const bool tolerated = codes[k] == 1 && std::find(partial.begin(), partial.end(), k) != partial.end();
    if (codes[k] != 0 && !tolerated)
      throw std::runtime_error(fmt::format("stage `edwards {}` failed with exit code {}; see {}",
                                           fmt::join(children[k].args, " "), codes[k], children[k].log));
  }
}

// The rate sweep as a child (`edwards sweep`, its points one at a time, each point's
// trajectories on the threads the child gets) into <dir>; rate_sweep.png is drawn afterwards.
edwards::cli::child rate_sweep_child(const sweep_stage& st, const std::string& packing, const std::string& dir,
                                     const std::string& log, std::uint64_t seed, double dt) {
  edwards::cli::child c;
  c.args = {"sweep", "--parameter", "rate", "-i", packing, "-d", dir, "-j", "1", "--no-figures", "--twin",
            "--control-variate", "--trajectories", std::to_string(st.trajectories), "--origins",
            std::to_string(st.origins), "--lags", std::to_string(st.lags), "--window-strain",
            fmt::format("{}", st.window), "--transient-strain", fmt::format("{}", st.transient), "-f", st.force,
            "--seed", std::to_string(seed), "--dt", fmt::format("{:.17g}", dt), "--values"};
  // Reduced rates in the command (the sweep's table gives both); converted here once.
  for (double r : st.rates_paper)
    c.args.push_back(fmt::format(
        "{}", edwards::unit_system::convert(r, "rate", edwards::unit_system::paper(), edwards::unit_system{})));
  c.log = log;
  return c;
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
  // The help from the plan itself, so that it cannot drift from the plan's numbers.
  const auto full = edwards::cli::reproduce_plan(false).pooled, quick = edwards::cli::reproduce_plan(true).pooled;
  sub->add_option("--pooled-packings", opt->pooled_packings,
                  fmt::format("independent packings N of the pooled stage (0: {}, quick {}), all at f = {} and the "
                              "first min({}, N) at {} too (quick: all at {}); the species ratio's error falls as 1 / "
                              "sqrt of the packings at a force, the stage's time grows with them (docs/tutorial.md 3)",
                              full.packings, quick.packings, fmt::join(full.fdt.forces, ", "),
                              full.larger_force_packings, fmt::join(full.larger_forces, ", "),
                              fmt::join(quick.fdt.forces, ", ")))
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            int k = -1;
            const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), k);
            const bool whole = ec == std::errc() && end == v.data() + v.size();
            if (whole && (k == 0 || (k >= 4 && k <= 256))) return std::string();
            return fmt::format("--pooled-packings = {} is out of range; accepted: 0 (the plan's) or 4 to 256 (errors "
                               "over packings need at least 4)", v);
          },
          "0 or 4-256"));
  return [opt] {
    namespace fs = std::filesystem;
    fs::create_directories(opt->dir);
    const auto at = [&](const std::string& name) { return (fs::path(opt->dir) / name).string(); };
    auto p = edwards::cli::reproduce_plan(opt->quick);
    if (opt->pooled_packings > 0) p.pooled.packings = opt->pooled_packings;
    const auto total0 = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, double>> timings;

    // 1. Packings, in-process: frictionless for the frictionless shear and the Edwards stages, and
    // frictional (mu = 0.3) for the frictional shear, compressed with friction on. Both volumes are
    // found by the sheared servo so that the pressure *during* shear is the target (at the
    // frictionless packing's volume a frictional shear holds 140 MPa; a frictional packing
    // prepared at rest at 10 MPa falls to 0.08 MPa once sheared: docs/tutorial.md, "Friction").
    auto t0 = std::chrono::steady_clock::now();
    const auto make_packing = [&](const std::string& file, const edwards::packing_parameters& pp) {
      auto pk = edwards::prepare_packing(pp);
      auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                              edwards::cli::command_line().argv, "pack");
      meta.seed = pp.seed;
      edwards::record_packing(meta, pp, pk.report);
      edwards::io::write_snapshot(at(file), pk.state, pk.box, 0, 0.0, meta);
      edwards::write_packing_summary(at(file), pk.report, meta);
      if (!pk.report.converged)
        throw std::runtime_error(fmt::format("stage packing: {} did not converge in {} steps", file, pp.max_steps));
      return std::move(pk.state.species_table);
    };
    edwards::packing_parameters pp;
    pp.grains = opt->grains;
    pp.seed = opt->seed;
    fmt::print(stderr, "reproduce: 1/7 packings ({} grains at {:.3g} G, frictionless and mu = 0.3)\n", pp.grains,
               pp.target_pressure);
    edwards::packing_parameters frictionless = pp;
    frictionless.shear_servo_strain = p.frictionless_servo_strain;
    const auto species = make_packing("packing.h5", frictionless);
    edwards::packing_parameters frictional = pp;
    frictional.contact.friction = 0.3;
    frictional.shear_servo_strain = p.frictional_servo_strain;
    make_packing("packing_frictional.h5", frictional);
    timings.emplace_back("packings", seconds_since(t0));

    // 2-4 and 7 in one queue of single-core runs (below); first the arguments they share.
    const auto fdt_args = [&](const std::string& in, const std::string& out, const fdt_stage& st, const char* mu,
                              std::uint64_t seed) {
      std::vector<std::string> a{"fdt", "-i", at(in), "-o", at(out), "--origins", std::to_string(st.origins),
                                 "--lags", std::to_string(st.lags), "--window-strain", fmt::format("{}", st.window),
                                 "--transient-strain", fmt::format("{}", st.transient), "--twin", "--control-variate",
                                 "--trajectories", std::to_string(st.trajectories), "--seed", std::to_string(seed),
                                 "--progress-seconds", "30", "--mu", mu, "--axes", st.axes, "-f"};
      a.insert(a.end(), st.forces.begin(), st.forces.end());
      return a;
    };
    // One time step for every frictionless fdt run (pool pools runs of one protocol): a fraction
    // of t_c at the target pressure (reproduce_plan.hpp), since each servoed packing's own pressure
    // at rest differs from it by a few per cent.
    const double frictionless_dt =
        p.frictionless_dt_fraction * edwards::hertz_contact_time(species, pp.contact, pp.target_pressure).contact_time;
    const auto dt_arg = [&](std::vector<std::string> a) {
      a.insert(a.end(), {"--dt", fmt::format("{:.17g}", frictionless_dt)});
      return a;
    };
    // The species ratio from independent packings pooled: each packing made by `edwards pack`, its
    // fdt run in the queue, then `edwards pool` (every packing a jackknife group, the grouping by
    // trajectory beside it, and each run alone as the error test across packings).
    t0 = std::chrono::steady_clock::now();
    fmt::print(stderr,
               "reproduce: 2-3/7 frictionless shear ({} trajectories x {} origins, window {} strain), frictional shear "
               "({} origins) and {} independent packings (volumes servoed over {} strain of shear; {} trajector{} x {} "
               "origins each at f = {}{}, pooled per force), logs in {}\n",
               p.frictionless.trajectories, p.frictionless.origins, p.frictionless.window, p.frictional.origins,
               p.pooled.packings, p.pooled.servo_strain, p.pooled.fdt.trajectories,
               p.pooled.fdt.trajectories == 1 ? "y" : "ies", p.pooled.fdt.origins, fmt::join(p.pooled.fdt.forces, ", "),
               p.pooled.larger_packings() > 0 && !p.pooled.larger_forces.empty()
                   ? fmt::format(", the first {} also at {}", p.pooled.larger_packings(),
                                 fmt::join(p.pooled.larger_forces, ", "))
                   : std::string(),
               opt->dir);
    // The pooled packings by `edwards pack`, --jobs at a time (the same bits as in-process: every
    // other option at its default, as in pp; exit 3, not converged, stops the run).
    std::vector<edwards::cli::child> packs, runs;
    edwards::cli::child pool{{"pool", "-o", at("pooled.h5")}, at("pooled.log")};
    for (int k = 0; k < p.pooled.packings; ++k) {
      const auto seed = opt->seed + 10 + static_cast<std::uint64_t>(k);
      const auto name = fmt::format("pooled_{}", seed);
      packs.push_back({{"pack", "--seed", std::to_string(seed), "--grains", std::to_string(pp.grains), "--pressure",
                        fmt::format("{:.17g}", pp.target_pressure), "--shear-servo-strain",
                        fmt::format("{}", p.pooled.servo_strain), "-o", at(name + "_packing.h5")},
                       at(name + "_packing.log")});
      // Packing k's forces: the paper's two, and 1e-4 ahead of them on the first few (pool's input
      // order is k's, so the first packing's force order is the pool's).
      auto st = p.pooled.fdt;
      st.forces = p.pooled.forces_of(k);
      runs.push_back({dt_arg(fdt_args(name + "_packing.h5", name + ".h5", st, "0", seed)), at(name + ".log")});
      pool.args.push_back(at(name + ".h5"));
    }
    run_stage(packs, opt->jobs);
    timings.emplace_back("independent packings, made", seconds_since(t0));
    // 2-4 and 7, one queue (every child a whole run on one core; subprocess.cpp shares the threads):
    // the main frictionless fdt first (the anneal reads it), the pooled packings' runs, then the
    // Edwards annealing at the frictionless packing's volume (T* endpoints from its T_dyn; one
    // trajectory), the frictional fdt, the quasi-static plateau (T_dyn and T_kin against the shear
    // rate), the long shear whose frames are the shear's inherent structures for stages 5-6, and
    // `edwards pool` once the pooled runs are done. Longest first, so that the cores end together.
    // Forces: reproduce_plan.cpp; docs/tutorial.md, "Choosing f".
    fmt::print(stderr,
               "reproduce: 4/7 (in the same queue) Edwards annealing (one trajectory, the paper's protocol), a shear of "
               "{} strain for the inherent structures, and 7/7 the rate sweep ({} rates, paper units {}; {} "
               "trajectories x {} origins of {} strain)\n",
               p.frames_strain, p.rate_sweep.rates_paper.size(), fmt::join(p.rate_sweep.rates_paper, ", "),
               p.rate_sweep.trajectories, p.rate_sweep.origins, p.rate_sweep.window);
    for (std::size_t k = 0; k < runs.size(); ++k) pool.after.push_back(k + 1);  // the pooled runs, after the insert
    runs.insert(runs.begin(), {dt_arg(fdt_args("packing.h5", "fdt_frictionless.h5", p.frictionless, "0", opt->seed)),
                               at("fdt_frictionless.log")});
    runs.push_back({{"anneal", "-i", at("fdt_frictionless.h5"), "-o", at("anneal.h5"), "--scale", p.anneal_scale,
                     "--seed", std::to_string(opt->seed)},
                    at("anneal.log"),
                    {0}});
    runs.push_back({fdt_args("packing_frictional.h5", "fdt_frictional.h5", p.frictional, "0.3", opt->seed),
                    at("fdt_frictional.log")});
    const std::size_t sweep_index = runs.size();
    runs.push_back(
        rate_sweep_child(p.rate_sweep, at("packing.h5"), at("rate_sweep"), at("rate_sweep.log"), opt->seed, frictionless_dt));
    runs.push_back({dt_arg({"shear", "-i", at("packing.h5"), "-o", at("shear_frames.h5"), "--strain", p.frames_strain,
                            "--frame-strain", "0.5", "--mu", "0", "--progress-seconds", "30"}),
                    at("shear_frames.log")});
    runs.push_back(pool);
    t0 = std::chrono::steady_clock::now();
    run_stage(runs, opt->jobs, {sweep_index});
    edwards::cli::run_script("plot_sweep", {at("rate_sweep/sweep.h5"), "--out", at("rate_sweep.png")});
    timings.emplace_back("fdt runs, anneal, rate sweep, frames' shear, pool", seconds_since(t0));

    // 5 and 6. Edwards' measure by population annealing, from a random and from the sheared start,
    // then by replica exchange over blocked states, the second sampler; each on every core (side by
    // side on one core each, the quick run took 44.5 s against about 32 s in turn: the population
    // stage's replicas share the cores well).
    std::vector<edwards::cli::child> measures(2);
    measures[0].args = {"population", "-i", at("fdt_frictionless.h5"), "-o", at("population.h5"), "--seed",
                        std::to_string(opt->seed), "--progress-seconds", "30", "--shear-trajectory", at("shear_frames.h5")};
    measures[0].args.insert(measures[0].args.end(), p.population.begin(), p.population.end());
    measures[0].log = at("population.log");
    measures[1].args = {"population", "-i", at("fdt_frictionless.h5"), "-o", at("exchange.h5"), "--seed",
                        std::to_string(opt->seed), "--progress-seconds", "30", "--shear-trajectory", at("shear_frames.h5")};
    measures[1].args.insert(measures[1].args.end(), p.exchange.begin(), p.exchange.end());
    measures[1].log = at("exchange.log");
    for (const auto& [k, line, label] :
         {std::tuple{0, "5/7 population annealing of the auxiliary model", "Edwards measure (population annealing)"},
          std::tuple{1, "6/7 replica exchange over blocked states", "Edwards measure (replica exchange)"}}) {
      t0 = std::chrono::steady_clock::now();
      fmt::print(stderr, "reproduce: {} (random and sheared starts)\n", line);
      std::vector<edwards::cli::child> one{measures[static_cast<std::size_t>(k)]};
      run_stage(one, 1);
      timings.emplace_back(label, seconds_since(t0));
    }


    // Figures and report, from the files alone.
    t0 = std::chrono::steady_clock::now();
    // One python process per file, --jobs at a time (each is mostly its interpreter's and
    // matplotlib's start-up).
    const std::vector<std::pair<std::string, std::string>> figures{
        {"fdt", "fdt_frictionless.h5"}, {"fdt", "fdt_frictional.h5"}, {"anneal", "anneal.h5"},
        {"population", "population.h5"}, {"population", "exchange.h5"}};
    std::atomic<std::size_t> next_figure{0};
    std::vector<std::thread> drawers;
    for (int d = 0; d < std::min<int>(opt->jobs, static_cast<int>(figures.size())); ++d)
      drawers.emplace_back([&] {
        for (auto k = next_figure++; k < figures.size(); k = next_figure++)
          edwards::cli::draw_figures(figures[k].first, at(figures[k].second));
      });
    for (auto& t : drawers) t.join();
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
      rm.set("pooled_packings", static_cast<std::int64_t>(p.pooled.packings));
      rm.set("pooled_larger_force_packings",
             static_cast<std::int64_t>(p.pooled.larger_forces.empty() ? 0 : p.pooled.larger_packings()));
      edwards::summary_writer w(rm);
      w.flag("/quick", opt->quick);
      for (const auto& [stage, file] : std::vector<std::pair<std::string, std::string>>{
               {"packing", "packing.h5"}, {"packing_frictional", "packing_frictional.h5"}, {"fdt_frictionless", "fdt_frictionless.h5"},
               {"fdt_frictional", "fdt_frictional.h5"}, {"anneal", "anneal.h5"}, {"population", "population.h5"},
               {"shear_frames", "shear_frames.h5"}, {"exchange", "exchange.h5"}, {"pooled", "pooled.h5"}}) {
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
