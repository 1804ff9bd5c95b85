// `edwards sweep`: T_dyn (and T_kin) against one parameter (shear rate, damping, pressure,
// friction, restitution, system size), beyond the paper. Every point is an `edwards fdt` run in a child process
// (HDF5 is not thread-safe; processes are), -j at a time; its results are read back from the
// attributes run_fdt writes (/results/f<j>/<species>, /results/kinetic/<species>, /results).
// Under mpirun the points are spread over the ranks (point k on rank k mod P, each rank -j at a
// time); rank 0 reads every point file and writes the table (the directory must be shared).
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include "axes_option.hpp"
#include "contact_options.hpp"
#include "edwards/core/ranks.hpp"
#include "edwards/core/units.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/fdt.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/summary.hpp"
#include "figures.hpp"
#include "registry.hpp"
#include "subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using edwards::cli::child;

struct sweep_options {
  std::string parameter;
  std::vector<double> values;
  edwards::fdt_parameters fdt;  // the base point: every option not swept
  edwards::packing_parameters pack;
  std::string input;            // an existing packing instead of `edwards pack`
  std::vector<std::string> packings;  // pressure and grains sweeps: one existing packing per value
  std::string dir = "sweep";
  int jobs = 2;
  bool figures = true;
  std::string units = "reduced";  // of --rate, --dt, --force and rate values; the table has both
};

// --units paper: rates, dt and forces given in the paper's units (R_u = R1 + R2) are converted
// to the toolkit's (R_u = R1) once, before anything runs; pressures are in G in both.
void to_reduced_units(sweep_options& o) {
  const auto from = edwards::unit_system::named(o.units);
  const edwards::unit_system to{};
  const auto c = [&](double v, const char* dim) { return edwards::unit_system::convert(v, dim, from, to); };
  o.fdt.shear_rate = c(o.fdt.shear_rate, "rate");
  o.fdt.dt = c(o.fdt.dt, "time");
  for (double& f : o.fdt.forces) f = c(f, "force");
  if (o.parameter == "rate")
    for (double& v : o.values) v = c(v, "rate");
}

const std::vector<std::string> parameters{"rate", "eta-n", "pressure", "friction", "restitution", "grains"};

// Pressure and grains sweeps prepare one packing per point; the others share one.
bool packing_per_point(const std::string& parameter) { return parameter == "pressure" || parameter == "grains"; }

// The fdt parameters of one point: the base with the swept value in place.
edwards::fdt_parameters point_parameters(const sweep_options& o, double v) {
  auto p = o.fdt;
  if (o.parameter == "rate") p.shear_rate = v;
  if (o.parameter == "eta-n") {
    p.contact.damping = "viscoelastic";
    p.contact.eta_n = v;
  }
  if (o.parameter == "friction") p.contact.friction = v;
  if (o.parameter == "restitution") {
    p.contact.damping = "restitution";
    p.contact.restitution = v;
  }
  return p;
}

// Refuses a bad sweep before any child starts, naming the option and the field.
void validate(sweep_options& o) {
  if (o.values.empty()) throw std::invalid_argument("--values: empty; accepted: one or more numbers");
  if (packing_per_point(o.parameter) && !o.input.empty())
    throw std::invalid_argument("--input = " + o.input + ": a " + o.parameter +
                                " sweep prepares one packing per point; accepted: no --input");
  if (!o.input.empty() && !fs::exists(o.input))
    throw std::invalid_argument("--input = " + o.input + ": no such file; accepted: an existing packing file");
  if (!o.packings.empty()) {
    // Per-point packings made beforehand (a 2,000-grain packing takes longer than its points):
    // each must be what the sweep would have prepared at its value, as its /parameters record.
    if (!packing_per_point(o.parameter))
      throw std::invalid_argument("--packings: given for --parameter " + o.parameter +
                                  "; accepted: only with --parameter pressure or grains (else --input)");
    if (o.packings.size() != o.values.size())
      throw std::invalid_argument(fmt::format("--packings: {} files for {} values; accepted: one per value",
                                              o.packings.size(), o.values.size()));
    for (std::size_t k = 0; k < o.packings.size(); ++k) {
      const auto& f = o.packings[k];
      if (!fs::exists(f))
        throw std::invalid_argument(fmt::format("--packings[{}] = {}: no such file; accepted: an existing packing", k, f));
      const bool p = o.parameter == "pressure";
      const auto v = edwards::io::read_attribute(f, "/parameters", p ? "target_pressure" : "grains");
      const double got = std::holds_alternative<double>(v) ? std::get<double>(v)
                         : std::holds_alternative<std::int64_t>(v) ? static_cast<double>(std::get<std::int64_t>(v))
                                                                   : std::nan("");
      const double want = o.values[k];
      if (!(std::abs(got - want) <= 1e-9 * std::abs(want)))
        throw std::invalid_argument(fmt::format("--packings[{}] = {}: prepared with {} = {}, not --values[{}] = {}; "
                                                "accepted: a packing prepared at the point's value",
                                                k, f, p ? "target_pressure" : "grains", got, k, want));
    }
  }
  // The options that are not swept first, with a valid value in the swept one, so that their
  // errors are reported as theirs and not as a value's.
  const edwards::fdt_parameters defaults;
  const double neutral = o.parameter == "rate"          ? defaults.shear_rate
                         : o.parameter == "eta-n"       ? defaults.contact.eta_n
                         : o.parameter == "friction"    ? defaults.contact.friction
                         : o.parameter == "restitution" ? defaults.contact.restitution
                                                        : 0.0;
  point_parameters(o, neutral).validate();
  for (std::size_t k = 0; k < o.values.size(); ++k) {
    const double v = o.values[k];
    try {
      if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("{} is not finite; accepted: finite", v));
      point_parameters(o, v).validate();
      if (o.parameter == "pressure") {
        auto pp = o.pack;
        pp.target_pressure = v;
        pp.validate();
      }
      if (o.parameter == "grains") {
        // A whole number of grains, at least 8: fewer leave no grain of one species inside the
        // box's interior, and the packing's own range (>= 2) would pass them.
        if (v != std::floor(v) || v < 8 || v > 1e7)
          throw std::invalid_argument(fmt::format("grains = {} is out of range; accepted: a whole number in [8, 1e7]", v));
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("--values[{}] = {} for --parameter {}: {}", k, v, o.parameter, e.what()));
    }
  }
  if (o.input.empty() && !packing_per_point(o.parameter)) o.pack.validate();
}

std::vector<std::string> pack_args(const sweep_options& o, double pressure, int grains, const std::string& out) {
  return {"pack", "--grains", std::to_string(grains), "--pressure", fmt::format("{}", pressure), "--seed",
          std::to_string(o.pack.seed), "-o", out};
}

std::vector<std::string> fdt_args(const edwards::fdt_parameters& p, const std::string& in, const std::string& out) {
  const auto& c = p.contact;
  std::vector<std::string> a{"fdt", "-i", in, "-o", out, "--no-figures", "--progress-seconds", "60",
                             "--rate", fmt::format("{}", p.shear_rate), "--dt", fmt::format("{}", p.dt),
                             "--transient-strain", fmt::format("{}", p.transient_strain),
                             "--origins", std::to_string(p.origins), "--window-strain", fmt::format("{}", p.window_strain),
                             "--lags", std::to_string(p.lags), "--seed", std::to_string(p.seed),
                             "--friction", fmt::format("{}", c.friction), "--damping", c.damping,
                             "--eta-n", fmt::format("{}", c.eta_n), "--tangential-ratio", fmt::format("{}", c.tangential_ratio),
                             "--gamma-n", fmt::format("{}", c.gamma_n), "--gamma-t", fmt::format("{}", c.gamma_t),
                             "--restitution", fmt::format("{}", c.restitution),
                             "--poisson-ratio", fmt::format("{}", c.poisson_ratio), "-f"};
  for (double f : p.forces) a.push_back(fmt::format("{}", f));
  if (p.twin) a.emplace_back("--twin");
  if (p.control_variate) a.emplace_back("--control-variate");
  a.insert(a.end(), {"--trajectories", std::to_string(p.trajectories), "--axes", edwards::axes_name(p.axes)});
  return a;
}

// Runs children -j at a time; returns their exit codes.
std::vector<int> run(std::vector<child>& c, int jobs, const char* what) {
  const auto& g = edwards::ranks();
  if (c.empty() && g.size() > 1) return {};
  fmt::print(stderr, "sweep: {} ({} run{}, {} at a time{})\n", what, c.size(), c.size() == 1 ? "" : "s", jobs,
             g.size() > 1 ? fmt::format(", on rank {} of {}", g.rank(), g.size()) : "");
  return edwards::cli::run_all(c, jobs);
}

// Every rank's point statuses on rank 0 (k and status, '\0'-separated: a status names a log path).
void gather_status(std::vector<std::string>& status, const std::vector<std::size_t>& mine) {
  const auto& g = edwards::ranks();
  if (g.size() == 1) return;
  std::string bytes;
  for (const auto k : mine) bytes += std::to_string(k) + '\0' + status[k] + '\0';
  for (const auto& part : g.gather(bytes))
    for (std::size_t at = 0; at < part.size();) {
      const auto a = part.find('\0', at), b = part.find('\0', a + 1);
      status.at(std::stoul(part.substr(at, a - at))) = part.substr(a + 1, b - a - 1);
      at = b + 1;
    }
}

// One column of the summary table.
struct column {
  std::string name, description;
  std::vector<double> values;
};

double attribute(const std::string& file, const std::string& object, const std::string& name) {
  return edwards::io::read_number(file, object, name);
}

std::string cell(double v) { return std::isfinite(v) ? fmt::format("{:.4e}", v) : std::string("nan"); }

// The readable table (stdout, Markdown): a column and its `<name>_error` column shown as one
// "value +- error" cell. The CSV and HDF5 files keep every column separate, at full precision.
struct shown_column {
  std::string name;
  std::vector<std::string> cells;
};

std::vector<shown_column> readable(const std::vector<column>& cols, const std::vector<std::string>& status) {
  std::vector<shown_column> out;
  for (const auto& c : cols) {
    if (c.name.size() > 6 && c.name.ends_with("_error")) continue;
    const column* err = nullptr;
    for (const auto& e : cols)
      if (e.name == c.name + "_error") err = &e;
    shown_column sc{c.name, {}};
    for (std::size_t r = 0; r < c.values.size(); ++r)
      sc.cells.push_back(err ? fmt::format("{:.3e} +- {:.1e}", c.values[r], err->values[r])
                             : (c.name == "origins" || c.name == "value" ? fmt::format("{:g}", c.values[r])
                                                                         : cell(c.values[r])));
    out.push_back(std::move(sc));
  }
  out.push_back({"status", status});
  return out;
}

void write_tables(const std::string& dir, const std::string& parameter, const std::vector<column>& cols,
                  const std::vector<std::string>& status) {
  const std::size_t rows = cols.front().values.size();
  std::ofstream csv(fs::path(dir) / "sweep.csv");
  for (const auto& c : cols) csv << c.name << ',';
  csv << "status\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (const auto& c : cols) csv << fmt::format("{:.8e}", c.values[r]) << ',';
    csv << '"' << status[r] << "\"\n";
  }
  std::ofstream md(fs::path(dir) / "sweep.md");
  md << "# edwards sweep over " << parameter << "\n\n";
  const auto shown = readable(cols, status);
  for (const auto& c : shown) md << "| " << c.name << " ";
  md << "|\n";
  for (std::size_t k = 0; k < shown.size(); ++k) md << "|---";
  md << "|\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (const auto& c : shown) md << "| " << c.cells[r] << " ";
    md << "|\n";
  }
  md << "\nErrors are one standard error: T_dyn and the species ratio by jackknife, over trajectories with "
        "--trajectories >= 4, else over time origins (each point's summary says which: `error_over`); T_kin, "
        "pressure and energy by batch means. Columns:\n\n";
  for (const auto& c : cols) md << "- `" << c.name << "`: " << c.description << "\n";
}

void print_table(const std::vector<column>& cols, const std::vector<std::string>& status) {
  const auto shown = readable(cols, status);
  std::vector<std::size_t> width;
  for (const auto& c : shown) {
    std::size_t w = c.name.size();
    for (const auto& x : c.cells) w = std::max(w, x.size());
    width.push_back(w);
  }
  for (std::size_t k = 0; k < shown.size(); ++k) fmt::print("{:>{}}  ", shown[k].name, width[k]);
  fmt::print("\n");
  for (std::size_t r = 0; r < status.size(); ++r) {
    for (std::size_t k = 0; k < shown.size(); ++k) fmt::print("{:>{}}  ", shown[k].cells[r], width[k]);
    fmt::print("\n");
  }
  std::fflush(stdout);  // before the plotting script writes to the same stream
}

// sweep.summary.json (docs/reference/summary.md): one row per point with the table's columns, a
// column and its `<name>_error` as one {value, error}, and the point's own fdt summary named.
template <class PointFile>
void write_summary(const std::string& h5, const edwards::io::run_metadata& meta, const std::vector<column>& cols,
                   const std::vector<std::string>& status, PointFile point_file) {
  edwards::summary_writer w(meta);
  w.text("/output", h5);
  for (const auto& c : cols)
    if (!(c.name.size() > 6 && c.name.ends_with("_error"))) w.text("/columns/" + c.name, c.description);
  std::size_t failed = 0;
  for (std::size_t r = 0; r < status.size(); ++r) {
    const std::string at = fmt::format("/rows/{}", r);
    w.text(at + "/status", status[r]).text(at + "/file", point_file(r));
    w.text(at + "/summary", edwards::summary_path(point_file(r)));
    for (const auto& c : cols) {
      if (c.name.size() > 6 && c.name.ends_with("_error")) continue;
      const column* err = nullptr;
      for (const auto& e : cols)
        if (e.name == c.name + "_error") err = &e;
      if (err) w.value_error(at + "/" + c.name, c.values[r], err->values[r]);
      else w.number(at + "/" + c.name, c.values[r]);
    }
    failed += status[r] != "ok";
  }
  w.integer("/failed_points", static_cast<std::int64_t>(failed));
  w.write(edwards::summary_path(h5));
}

const edwards::cli::registrar sweep{{"sweep", 45, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<sweep_options>();
  auto& base = *opt;
  base.fdt.forces = {1.7e-5};  // one branch per point by default: each force costs one more shear
  auto* sub = app.add_subcommand("sweep", "T_dyn and T_kin against shear rate, damping, pressure, friction or restitution");
  sub->add_option("--parameter", base.parameter, "what to sweep: rate, eta-n, pressure, friction, restitution, grains")
      ->required()->check(CLI::IsMember(parameters));
  sub->add_option("--values", base.values, "the values of the swept parameter, one point each")->required()->expected(1, -1);
  sub->add_option("-d,--output-dir", base.dir, "directory for the packings, the point files, logs, table (sweep.h5, sweep.summary.json) and plot")
      ->capture_default_str();
  sub->add_option("-j,--jobs", base.jobs, "points run in parallel (child processes; per rank under mpirun)")->capture_default_str()
      ->check(CLI::Range(1, 64));
  sub->add_option("-i,--input", base.input, "an existing packing for every point (default: `edwards pack` one)");
  sub->add_option("--packings", base.packings,
                  "pressure or grains sweeps: one existing packing per value, in order, instead of preparing them")
      ->expected(1, -1);
  sub->add_option("--grains", base.pack.grains, "grains of the prepared packing(s) (unless swept)")->capture_default_str();
  sub->add_option("--pressure", base.pack.target_pressure, "pressure of the prepared packing (unless swept)")
      ->capture_default_str();
  sub->add_option("--seed", base.pack.seed, "seed of the packing(s) and of the response signs (the same at every point)")
      ->capture_default_str();
  sub->add_option("--rate", base.fdt.shear_rate, "shear rate (unless swept)")->capture_default_str();
  sub->add_option("--dt", base.fdt.dt, "time step (0: t_c/50 at each packing's pressure)")->capture_default_str();
  sub->add_option("--transient-strain", base.fdt.transient_strain, "strain sheared before the first origin")
      ->capture_default_str();
  sub->add_option("--origins", base.fdt.origins, "time origins per point")->capture_default_str();
  sub->add_option("--window-strain", base.fdt.window_strain, "each origin's window, in strain")->capture_default_str();
  sub->add_option("--lags", base.fdt.lags, "samples per window")->capture_default_str();
  sub->add_option("--force,-f", base.fdt.forces, "force amplitude(s) f")->capture_default_str()->expected(1, -1);
  sub->add_flag("--twin", base.fdt.twin, "twin runs: chi from perturbed minus unperturbed displacement");
  edwards::cli::add_axes_option(sub, base.fdt.axes);
  sub->add_flag("--control-variate", base.fdt.control_variate,
                "with --twin: chi = chi_pert - beta(t) chi_unpert, the variance-minimising beta (as fdt)");
  sub->add_option("--trajectories", base.fdt.trajectories,
                  "independent sheared trajectories per point, pooled, errors over trajectories (as fdt)")
      ->capture_default_str();
  sub->add_flag("!--no-figures", base.figures, "do not draw sweep.png");
  sub->add_option("--units", base.units,
                  "units of --rate, --dt, --force and rate values: reduced (R_u = R1) or paper (R_u = R1 + R2); "
                  "the table gives temperatures in both")
      ->capture_default_str()->check(CLI::IsMember({"reduced", "paper"}));
  edwards::cli::add_contact_options(sub, base.fdt.contact);
  return [opt] {
    auto& o = *opt;
    o.fdt.seed = o.pack.seed;
    to_reduced_units(o);
    validate(o);
    fs::create_directories(o.dir);
    const auto at = [&](const std::string& name) { return (fs::path(o.dir) / name).string(); };
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = o.values.size();
    const auto& ranks = edwards::ranks();
    const auto mine = edwards::items_of_rank(n, ranks.rank(), ranks.size());  // all of them on one process

    // 1. Packings: one shared (rank 0's), or one per pressure (with its point).
    std::vector<std::string> packing(n, o.input.empty() ? at("packing.h5") : o.input);
    std::vector<std::string> status(n, "ok");
    if (!o.packings.empty()) packing = o.packings;
    if (o.input.empty() && o.packings.empty()) {
      std::vector<child> packs;
      if (packing_per_point(o.parameter)) {
        const bool p = o.parameter == "pressure";
        for (std::size_t k = 0; k < n; ++k) packing[k] = at(fmt::format("packing_{:02d}.h5", k));
        for (const auto k : mine)
          packs.push_back({pack_args(o, p ? o.values[k] : o.pack.target_pressure,
                                     p ? o.pack.grains : static_cast<int>(o.values[k]), packing[k]),
                           at(fmt::format("packing_{:02d}.log", k))});
      } else if (ranks.root()) {
        packs.push_back({pack_args(o, o.pack.target_pressure, o.pack.grains, packing[0]), at("packing.log")});
      }
      const auto codes = run(packs, o.jobs, "preparing packings");
      for (std::size_t m = 0; m < packs.size(); ++m) {
        const std::size_t k = packing_per_point(o.parameter) ? mine[m] : 0;
        // Exit 3: the servo did not converge, the packing was written anyway; the point runs.
        if (codes[m] == 0 || codes[m] == 3) continue;
        if (!packing_per_point(o.parameter))
          throw std::runtime_error(fmt::format("`edwards {}` failed with exit code {}; see {}",
                                               fmt::join(packs[m].args, " "), codes[m], packs[m].log));
        status[k] = fmt::format("pack failed (exit {}), see {}", codes[m], packs[m].log);
      }
    }
    ranks.barrier();  // the shared packing is there before any rank starts a point

    // 2. The points.
    std::vector<child> points;
    std::vector<std::size_t> point_of;
    for (const auto k : mine) {
      if (status[k] != "ok") continue;
      points.push_back({fdt_args(point_parameters(o, o.values[k]), packing[k], at(fmt::format("point_{:02d}.h5", k))),
                        at(fmt::format("point_{:02d}.log", k))});
      point_of.push_back(k);
    }
    const auto codes = run(points, o.jobs, fmt::format("fdt over {} = {}", o.parameter, fmt::join(o.values, ", ")).c_str());
    for (std::size_t m = 0; m < points.size(); ++m)
      if (codes[m] != 0) status[point_of[m]] = fmt::format("fdt failed (exit {}), see {}", codes[m], points[m].log);
    gather_status(status, mine);
    // Rank 0 writes the table; the others are done (exit 0 whatever the points did: rank 0's code
    // is the run's, and a non-zero exit would make mpirun stop rank 0 while it writes).
    if (!ranks.root()) return 0;

    // 3. The table, from the point files.
    std::vector<std::string> species;
    for (std::size_t k = 0; k < n && species.empty(); ++k)
      if (status[k] == "ok")
        for (const auto& s : edwards::io::read_packing(packing[k]).state.species_table) species.push_back(s.name);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<column> cols{{"value", "the swept parameter, " + o.parameter, o.values}};
    const auto add = [&](std::string name, std::string description, auto get) {
      column c{std::move(name), std::move(description), std::vector<double>(n, nan)};
      for (std::size_t k = 0; k < n; ++k) {
        if (status[k] != "ok") continue;
        try {
          c.values[k] = get(at(fmt::format("point_{:02d}.h5", k)));
        } catch (const std::exception& e) {
          status[k] = fmt::format("unreadable: {}", e.what());
        }
      }
      cols.push_back(std::move(c));
    };
    const auto to_paper = [](double v, const char* dim) {
      return edwards::unit_system::convert(v, dim, edwards::unit_system{}, edwards::unit_system::paper());
    };
    const auto& forces = o.fdt.forces;
    for (std::size_t j = 0; j < forces.size(); ++j) {
      const std::string suffix = forces.size() > 1 ? fmt::format("_f{}", j) : "";
      const std::string group = fmt::format("/results/f{}", j);
      for (const auto& s : species) {
        add("T_dyn_" + s + suffix, fmt::format("Einstein temperature of species {} at f = {}", s, forces[j]),
            [&](const std::string& f) { return attribute(f, group + "/" + s, "T_dyn"); });
        add("T_dyn_" + s + suffix + "_error", "its jackknife error",
            [&](const std::string& f) { return attribute(f, group + "/" + s, "T_dyn_error"); });
        add("T_dyn_paper_" + s + suffix, "the same in the paper's units (R_u = R1 + R2)",
            [&](const std::string& f) { return to_paper(attribute(f, group + "/" + s, "T_dyn"), "temperature"); });
        add("T_dyn_paper_" + s + suffix + "_error", "its error in the paper's units",
            [&](const std::string& f) { return to_paper(attribute(f, group + "/" + s, "T_dyn_error"), "temperature"); });
      }
      if (species.size() >= 2) {
        add("species_ratio" + suffix, fmt::format("T_dyn_{} / T_dyn_{}", species[0], species[1]),
            [&](const std::string& f) { return attribute(f, group, "species_ratio"); });
        add("species_ratio" + suffix + "_error", "its jackknife error",
            [&](const std::string& f) { return attribute(f, group, "species_ratio_error"); });
      }
    }
    for (const auto& s : species) {
      add("T_kin_x_" + s, "kinetic temperature m <(v_x - <v_x>)^2> of species " + s,
          [&](const std::string& f) { return attribute(f, "/results/kinetic/" + s, "T_kin_x"); });
      add("T_kin_x_" + s + "_error", "its batch-means error",
          [&](const std::string& f) { return attribute(f, "/results/kinetic/" + s, "T_kin_x_error"); });
      add("T_kin_x_paper_" + s, "the same in the paper's units (R_u = R1 + R2)",
          [&](const std::string& f) { return to_paper(attribute(f, "/results/kinetic/" + s, "T_kin_x"), "temperature"); });
    }
    add("pressure", "mean pressure during the shear", [](const std::string& f) { return attribute(f, "/results", "pressure"); });
    add("pressure_error", "its batch-means error",
        [](const std::string& f) { return attribute(f, "/results", "pressure_error"); });
    add("pressure_mpa", "the same in MPa (glass: G = 29 GPa)", [](const std::string& f) {
      return attribute(f, "/results", "pressure") * edwards::unit_system{}.pressure_pa() / 1e6;
    });
    add("energy_mean", "mean elastic energy of the whole packing (all grains) during the shear",
        [](const std::string& f) { return attribute(f, "/results", "energy_mean"); });
    add("energy_mean_error", "its batch-means error",
        [](const std::string& f) { return attribute(f, "/results", "energy_mean_error"); });
    add("origins", "completed time origins",
        [](const std::string& f) { return attribute(f, "/results", "completed_origins"); });
    // Last, so the table's first columns stay value, T_dyn_<species>, ...
    if (o.parameter == "rate") {
      column c{"value_paper", "the swept rate in the paper's units (R_u = R1 + R2)", o.values};
      for (double& v : c.values) v = to_paper(v, "rate");
      cols.push_back(std::move(c));
    }

    print_table(cols, status);
    write_tables(o.dir, o.parameter, cols, status);
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "sweep");
    meta.seed = o.pack.seed;
    meta.set("parameter", o.parameter).set("values", fmt::format("{}", fmt::join(o.values, " ")));
    meta.set("grains", static_cast<std::int64_t>(o.pack.grains)).set("input", o.input);
    meta.set("packings", fmt::format("{}", fmt::join(o.packings, " ")));
    meta.set("base_pressure", o.pack.target_pressure).set("base_shear_rate", o.fdt.shear_rate);
    meta.set("origins", static_cast<std::int64_t>(o.fdt.origins)).set("window_strain", o.fdt.window_strain);
    meta.set("transient_strain", o.fdt.transient_strain).set("lags", static_cast<std::int64_t>(o.fdt.lags));
    meta.set("forces", fmt::format("{}", fmt::join(forces, " "))).set("twin", static_cast<std::int64_t>(o.fdt.twin));
    meta.set("control_variate", static_cast<std::int64_t>(o.fdt.control_variate));
    meta.set("trajectories", static_cast<std::int64_t>(o.fdt.trajectories));
    meta.set("base_friction", o.fdt.contact.friction).set("base_damping", o.fdt.contact.damping);
    meta.set("base_eta_n", o.fdt.contact.eta_n).set("base_restitution", o.fdt.contact.restitution);
    meta.set("species", fmt::format("{}", fmt::join(species, " ")));
    meta.set("mpi_ranks", static_cast<std::int64_t>(ranks.size()));
    meta.set("input_units", o.units).set("units", "reduced: G = 1, rho = 1, R_u = R1; *_paper columns: R_u = R1 + R2");
    {
      edwards::io::trajectory_writer h5(at("sweep.h5"), meta);
      for (const auto& c : cols) h5.write_dataset("/sweep/" + c.name, c.values, {{"description", c.description}});
      h5.set_attribute("/sweep", "parameter", o.parameter);
      std::string names;
      for (const auto& c : cols) names += (names.empty() ? "" : " ") + c.name;
      h5.set_attribute("/sweep", "columns", names);
      std::size_t failed = 0;
      for (std::size_t k = 0; k < n; ++k) {
        h5.set_attribute(fmt::format("/sweep/points/{:02d}", k), "file", at(fmt::format("point_{:02d}.h5", k)));
        h5.set_attribute(fmt::format("/sweep/points/{:02d}", k), "status", status[k]);
        failed += status[k] != "ok";
      }
      h5.set_attribute("/sweep", "failed_points", static_cast<std::int64_t>(failed));
      h5.close();
    }
    write_summary(at("sweep.h5"), meta, cols, status, [&](std::size_t k) { return at(fmt::format("point_{:02d}.h5", k)); });
    if (o.figures) edwards::cli::run_script("plot_sweep", {at("sweep.h5")});
    fmt::print("sweep: {} points in {:.1f} s; table {} and {}, summary {} and {}\n", n,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), at("sweep.csv"),
               at("sweep.md"), at("sweep.h5"), edwards::summary_path(at("sweep.h5")));
    for (const auto& s : status)
      if (s != "ok") return 1;
    return 0;
  };
}}};

}  // namespace
