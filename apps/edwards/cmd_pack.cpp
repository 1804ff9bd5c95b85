// `edwards pack`: prepare a packing (random gas -> compression -> pressure servo -> at rest).
#include <fmt/core.h>

#include "edwards/io/lammps_data.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/packing.hpp"
#include "edwards/protocols/summary.hpp"
#include "registry.hpp"

namespace {

struct pack_options {
  edwards::packing_parameters p;
  std::string output = "packing.h5";
  std::string lammps;  // also a LAMMPS data file, for `lmp` (docs/lammps.md)
};

const edwards::cli::registrar pack{{"pack", 10, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<pack_options>();
  auto* sub = app.add_subcommand("pack", "prepare a mechanically stable binary packing at a target pressure");
  sub->add_option("--grains", opt->p.grains, "number of grains")->capture_default_str();
  sub->add_option("--large-fraction", opt->p.large_fraction, "number fraction of large grains")->capture_default_str();
  sub->add_option("--pressure", opt->p.target_pressure, "target pressure, units of G (3.45e-4 = 10 MPa glass)")
      ->capture_default_str();
  sub->add_option("--fraction", opt->p.target_fraction, "target volume fraction instead of pressure (0: off)")
      ->capture_default_str();
  sub->add_option("--friction,--mu", opt->p.contact.friction,
                  "Coulomb friction mu during the compression (0: frictionless; > 0: a frictional packing)")
      ->capture_default_str();
  sub->add_option("--shear-servo-strain", opt->p.shear_servo_strain,
                  "then shear this strain with the pressure servo on and keep the mean volume: the target pressure "
                  "holds during constant-volume shear (0: off)")
      ->capture_default_str();
  sub->add_option("--shear-servo-rate", opt->p.shear_servo_rate, "shear rate of the sheared servo")
      ->capture_default_str();
  sub->add_option("--seed", opt->p.seed, "random seed")->capture_default_str();
  sub->add_option("--dt", opt->p.dt, "time step (0: t_c/50 at the target pressure)")->capture_default_str();
  sub->add_option("--max-steps", opt->p.max_steps, "give up after this many steps")->capture_default_str();
  sub->add_option("-o,--output", opt->output, "output file (H5MD); <output>.summary.json beside it")->capture_default_str();
  sub->add_option("--lammps", opt->lammps,
                  "also write the packing as a LAMMPS data file (atom_style sphere, for read_data)");
  return [opt] {
    auto result = edwards::prepare_packing(opt->p, [](std::uint64_t step, double phi, double p) {
      fmt::print(stderr, "pack: step {:>8}  phi {:.4f}  pressure {:.4e}\n", step, phi, p);
    });
    const auto& r = result.report;
    fmt::print("packing: {} grains, phi = {:.4f}, pressure = {:.4e} (target {:.4e}), z = {:.3f}, "
               "z without rattlers = {:.3f} ({} rattlers), max overlap {:.3e}, {} steps, dt = {:.4g}, {}\n",
               result.state.size(), r.fraction, r.pressure, opt->p.target_pressure, r.coordination,
               r.coordination_no_rattlers, r.rattlers, r.max_overlap, r.steps, r.dt,
               r.converged ? "converged" : "NOT converged");
    if (r.servo_strain > 0.0)
      fmt::print("sheared servo: {:.3g} strain; at the volume kept, pressure under shear {:.4e} +- {:.2e}\n",
                 r.servo_strain, r.sheared_pressure, r.sheared_pressure_error);
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "pack");
    meta.seed = opt->p.seed;
    record_packing(meta, opt->p, r);
    edwards::io::write_snapshot(opt->output, result.state, result.box, 0, 0.0, meta);
    edwards::write_packing_summary(opt->output, r, meta);
    fmt::print("written {} and {}\n", opt->output, edwards::summary_path(opt->output));
    if (!opt->lammps.empty()) {
      edwards::io::write_lammps_data(opt->lammps, result.state, result.box,
                                     fmt::format("edwards pack, seed {}, code {}", opt->p.seed, meta.code_version));
      fmt::print("written {}\n", opt->lammps);
    }
    if (!r.converged)
      fmt::print(stderr, "pack: the servo did not converge within --max-steps = {}; the packing was written anyway\n",
                 opt->p.max_steps);
    return r.converged ? 0 : 3;
  };
}}};

}  // namespace
