// `edwards fdt`: shear, measure B and chi over many time origins, analyse (paper Figs. 1 and 2).
#include <fmt/core.h>

#include "axes_option.hpp"
#include "contact_options.hpp"
#include "edwards/core/ranks.hpp"
#include "edwards/core/units.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/fdt.hpp"
#include "fdt_lammps.hpp"
#include "figures.hpp"
#include "registry.hpp"
#include "run_options.hpp"

namespace {

struct fdt_options_cli {
  edwards::fdt_parameters p;
  std::string input = "packing.h5";
  bool figures = true;
  double t_min = 0.0;
  std::string restart;
  std::string units = "reduced";
  std::string backend = "native";
};

// --units paper: the rate, forces, dt and t_min were given in the paper's units (R_u = R1 + R2);
// the run itself is in the toolkit's (R_u = R1), so they are converted once, here.
void to_reduced_units(fdt_options_cli& o) {
  const auto from = edwards::unit_system::named(o.units);
  const edwards::unit_system to{};
  const auto c = [&](double v, const char* dim) { return edwards::unit_system::convert(v, dim, from, to); };
  o.p.shear_rate = c(o.p.shear_rate, "rate");
  o.p.dt = c(o.p.dt, "time");
  o.t_min = c(o.t_min, "time");
  for (double& f : o.p.forces) f = c(f, "force");
}

const edwards::cli::registrar fdt{{"fdt", 30, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<fdt_options_cli>();
  auto* sub = app.add_subcommand("fdt", "Einstein-relation temperature: MSD and response to a small force under shear");
  sub->add_option("-i,--input", opt->input, "packing file (H5MD or LAMMPS data)")->capture_default_str();
  sub->add_option("-o,--output", opt->p.output, "output HDF5 file with every series, fit and parameter; <output>.summary.json beside it")
      ->capture_default_str();
  sub->add_option("--rate", opt->p.shear_rate, "shear rate")->capture_default_str();
  sub->add_option("--dt", opt->p.dt, "time step (0: t_c/50 at the packing's pressure)")->capture_default_str();
  sub->add_option("--transient-strain", opt->p.transient_strain, "strain sheared before the first origin")
      ->capture_default_str();
  sub->add_option("--origins", opt->p.origins, "number of time origins (realisations)")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_option("--window-strain", opt->p.window_strain, "duration of each origin's measurement, in strain")
      ->capture_default_str();
  sub->add_option("--lags", opt->p.lags, "samples per window")->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_option("--force,-f", opt->p.forces, "force amplitude(s) f; several give one branch each")
      ->capture_default_str()->expected(1, -1);
  sub->add_flag("--twin", opt->p.twin, "twin runs: chi from perturbed minus unperturbed displacement");
  edwards::cli::add_axes_option(sub, opt->p.axes);
  sub->add_option("--seed", opt->p.seed, "seed of the random signs eps_i")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_flag("--control-variate", opt->p.control_variate,
                "with --twin: chi = chi_pert - beta(t) chi_unpert, beta the variance-minimising weight in [0, 1]");
  sub->add_option("--trajectories", opt->p.trajectories,
                  "independent sheared trajectories, run on all threads (--threads) and, under mpirun, spread over the ranks; "
                  "pooled; errors over trajectories")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_option("--trajectory-kick", opt->p.trajectory_kick,
                  "sd of the random start velocity of trajectories 2.., in units of rate L / 2 (decorrelates them)")
      ->capture_default_str();
  sub->add_option("--units", opt->units,
                  "units of --rate, --force, --dt, --t-min: reduced (R_u = R1) or paper (R_u = R1 + R2, docs/units.md)")
      ->capture_default_str()->check(CLI::IsMember({"reduced", "paper"}));
  sub->add_option("--einstein-factor", opt->p.analysis.einstein_factor, "B = factor T chi (1-D Einstein: 2)")
      ->capture_default_str();
  sub->add_option("--t-min", opt->t_min, "start of the fit window in lag time (0: automatic rule)")
      ->capture_default_str();
  sub->add_option("--backend", opt->backend,
                  "dynamics: native, or lammps (LAMMPS through its library; damping none or viscoelastic; under mpirun "
                  "-np K its domain decomposition; checkpoints at origin-window boundaries; docs/lammps.md)")
      ->capture_default_str()->check(CLI::IsMember({"native", "lammps"}));
  edwards::cli::add_run_options(sub, opt->p.checkpoint, opt->restart, opt->p.control, opt->p.health);
  sub->add_flag("!--no-figures", opt->figures, "do not draw the PNG figures");
  edwards::cli::add_contact_options(sub, opt->p.contact);
  return [opt, sub] {
    to_reduced_units(*opt);
    if (opt->t_min > 0.0) opt->p.analysis.window.t_min = opt->t_min;
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "fdt");
    meta.set("input", opt->input);
    meta.set("input_units", opt->units);
    const bool lammps = opt->backend == "lammps";
    const edwards::cli::fdt_lammps_request request{opt->restart};
    const auto summary = lammps                 ? edwards::cli::fdt_with_lammps(opt->input, opt->p, request, meta)
                         : opt->restart.empty() ? edwards::run_fdt(edwards::io::read_packing(opt->input), opt->p, meta)
                                                : edwards::resume_fdt(opt->restart, opt->p, meta);
    // Under mpirun rank 0 holds the results, wrote the files and gives the exit code; the others
    // only took part. They return 0 even for a stopped run: a non-zero exit makes mpirun kill the
    // job, rank 0 included, which may still be writing its summary.
    if (!edwards::ranks().root()) return 0;
    fmt::print("{}", edwards::format_summary(summary));
    for (const auto& pf : summary.per_force) fmt::print("\n{}", pf.fdt.summary_table());
    fmt::print("  output          {}\n", opt->p.output);
    if (lammps)
      fmt::print("  backend         LAMMPS on {} MPI rank{}\n", edwards::ranks().size(), edwards::ranks().size() == 1 ? "" : "s");
    else if (edwards::ranks().size() > 1)
      fmt::print("  ranks           {} MPI ranks ({})\n", edwards::ranks().size(), edwards::ranks().implementation());
    if (opt->figures && !summary.interrupted) edwards::cli::draw_figures("fdt", opt->p.output);
    return summary.interrupted ? edwards::run_control::interrupted_exit_code() : 0;
  };
}}};

}  // namespace
