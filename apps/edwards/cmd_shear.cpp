// `edwards shear`: shear a packing at constant volume with Lees-Edwards boundaries.
#include <fmt/core.h>

#include "contact_options.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/shear.hpp"
#include "registry.hpp"

namespace {

struct shear_options {
  edwards::shear_parameters p;
  std::string input = "packing.h5";
};

const edwards::cli::registrar shear{{"shear", 20, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<shear_options>();
  auto* sub = app.add_subcommand("shear", "shear a packing (H5MD or LAMMPS data file) at constant volume");
  sub->add_option("-i,--input", opt->input, "packing file: H5MD from `edwards pack`, or a LAMMPS data file")
      ->capture_default_str();
  sub->add_option("-o,--output", opt->p.output, "output H5MD file (trajectory and observables)")->capture_default_str();
  sub->add_option("--rate", opt->p.shear_rate, "shear rate gammadot (flow y, gradient z)")->capture_default_str();
  sub->add_option("--strain", opt->p.strain, "total strain to run")->capture_default_str();
  sub->add_option("--steps", opt->p.steps, "steps to run (overrides --strain)")->capture_default_str();
  sub->add_option("--dt", opt->p.dt, "time step (0: t_c/50 at the packing's pressure)")->capture_default_str();
  sub->add_option("--sample-every", opt->p.sample_every, "steps between observable samples (0: auto)")
      ->capture_default_str();
  sub->add_option("--frame-every", opt->p.frame_every, "steps between trajectory frames (0: first and last)")
      ->capture_default_str();
  sub->add_option("--profile-bins", opt->p.profile_bins, "bins of the velocity profile v_y(z)")->capture_default_str();
  sub->add_flag("--keep-velocities", opt->p.keep_velocities, "start from the file's velocities, not the linear profile");
  sub->add_option("--progress-seconds", opt->p.control.progress_seconds, "seconds between progress lines (0: off)")
      ->capture_default_str();
  edwards::cli::add_contact_options(sub, opt->p.contact);
  return [opt] {
    const auto start = edwards::io::read_packing(opt->input);
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc, edwards::cli::command_line().argv, "shear");
    meta.set("input", opt->input);
    const auto summary = edwards::run_shear(start, opt->p, meta);
    fmt::print("{}", edwards::format_summary(summary));
    fmt::print("  output          {}\n", opt->p.output);
    return summary.interrupted ? 130 : 0;
  };
}}};

}  // namespace
