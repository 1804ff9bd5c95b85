// `edwards shear`: shear a packing at constant volume with Lees-Edwards boundaries.
#include <fmt/core.h>

#include "contact_options.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/shear.hpp"
#include "registry.hpp"
#include "run_options.hpp"
#include "shear_lammps.hpp"

namespace {

struct shear_options {
  edwards::shear_parameters p;
  std::string input = "packing.h5";
  std::string restart;
  std::string backend = "native";
};

const edwards::cli::registrar shear{{"shear", 20, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<shear_options>();
  auto* sub = app.add_subcommand("shear", "shear a packing (H5MD or LAMMPS data file) at constant volume");
  sub->add_option("-i,--input", opt->input, "packing file: H5MD from `edwards pack`, or a LAMMPS data file")
      ->capture_default_str();
  sub->add_option("-o,--output", opt->p.output, "output H5MD file (trajectory and observables); <output>.summary.json beside it")->capture_default_str();
  sub->add_option("--rate", opt->p.shear_rate, "shear rate gammadot (flow y, gradient z)")->capture_default_str();
  sub->add_option("--strain", opt->p.strain, "total strain to run")->capture_default_str();
  sub->add_option("--steps", opt->p.steps, "steps to run (overrides --strain)")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_option("--dt", opt->p.dt, "time step (0: t_c/50 at the packing's pressure)")->capture_default_str();
  sub->add_option("--sample-every", opt->p.sample_every, "steps between observable samples (0: auto)")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_option("--frame-every", opt->p.frame_every, "steps between trajectory frames (0: first and last)")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_option("--frame-strain", opt->p.frame_strain, "strain between trajectory frames (instead of --frame-every)")
      ->capture_default_str();
  sub->add_option("--profile-bins", opt->p.profile_bins, "bins of the velocity profile v_y(z)")
      ->capture_default_str()->check(edwards::cli::whole_number);
  sub->add_flag("--keep-velocities", opt->p.keep_velocities, "start from the file's velocities, not the linear profile");
  sub->add_option("--backend", opt->backend,
                  "dynamics: native, or lammps (LAMMPS through its library; run under mpirun -np K for its "
                  "domain decomposition; checkpoints fork LAMMPS, exact restarts; docs/lammps.md)")
      ->capture_default_str()->check(CLI::IsMember({"native", "lammps"}));
  edwards::cli::add_run_options(sub, opt->p.checkpoint, opt->restart, opt->p.control, opt->p.health);
  edwards::cli::add_contact_options(sub, opt->p.contact);
  return [opt] {
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc, edwards::cli::command_line().argv, "shear");
    meta.set("input", opt->input);
    if (opt->backend == "lammps") return edwards::cli::shear_with_lammps(opt->input, opt->p, opt->restart, meta);
    const auto summary = opt->restart.empty()
                             ? edwards::run_shear(edwards::io::read_packing(opt->input), opt->p, meta)
                             : edwards::resume_shear(opt->restart, opt->p, meta);
    fmt::print("{}", edwards::format_summary(summary));
    fmt::print("  output          {}\n", opt->p.output);
    return summary.interrupted ? edwards::run_control::interrupted_exit_code() : 0;
  };
}}};

}  // namespace
