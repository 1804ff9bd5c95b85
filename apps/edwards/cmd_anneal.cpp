// `edwards anneal`: Edwards temperature by the auxiliary model (paper Fig. 3, PHYSICS.md section 6).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/anneal.hpp"
#include "figures.hpp"
#include "registry.hpp"
#include "run_options.hpp"

namespace {

struct anneal_options {
  edwards::anneal_parameters p;
  std::string input = "fdt.h5";
  std::string reference;  // "": the input file
  int force_index = 0;
  bool figures = true;
  double scale = 1.0;
  std::string restart;
};

const edwards::cli::registrar anneal{{"anneal", 40, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<anneal_options>();
  auto& p = opt->p;
  auto* sub = app.add_subcommand(
      "anneal", "Edwards temperature: anneal exp(-E/T* - E_block/T_aux) at the sheared volume to blocked states");
  sub->add_option("-i,--input", opt->input, "sheared state: last frame of an `edwards fdt` or `edwards shear` file")
      ->capture_default_str();
  sub->add_option("--reference", opt->reference, "file with the shear energy series and T_dyn (default: the input)");
  sub->add_option("--reference-force", opt->force_index, "T_dyn from /results/f<index> of the reference")
      ->capture_default_str();
  sub->add_option("--reference-batches", p.reference_batches, "batches for the batch-means error of <E>")
      ->capture_default_str();
  sub->add_option("--reference-skip", p.reference_skip, "fraction of the shear energy series dropped as transient")
      ->capture_default_str();
  sub->add_option("-o,--output", p.output, "output HDF5 file (H5MD: final states, series, results, parameters); <output>.summary.json beside it")
      ->capture_default_str();
  sub->add_option("--t-star-a", p.t_star_a, "T* at A")->capture_default_str();
  sub->add_option("--t-aux-a", p.t_aux_a, "T_aux at A")->capture_default_str();
  sub->add_option("--t-star-b", p.t_star_b, "T* at the branch point B")->capture_default_str();
  sub->add_option("--t-aux-b", p.t_aux_b, "T_aux at B")->capture_default_str();
  sub->add_option("--t-aux-final", p.t_aux_final, "T_aux at the end of every path's ramp")->capture_default_str();
  sub->add_option("--quench-temperature", p.quench_temperature, "T* = T_aux of the final quench")->capture_default_str();
  sub->add_option("--t-dyn", p.t_dyn, "path-1 endpoint T* (0: T_dyn of the reference file)")->capture_default_str();
  sub->add_option("--path2-factor", p.path2_factor, "path-2 endpoint is T_dyn / factor")->capture_default_str();
  sub->add_option("--path-order", p.path_order,
                  "together (paper: T* and T_aux in one stage) or t_star_first (T* at T_aux_B, then T_aux)")
      ->capture_default_str();
  sub->add_option("--t-star-fraction", p.t_star_fraction, "t_star_first: fraction of --path-steps for the T* stage")
      ->capture_default_str();
  sub->add_option("--equilibrate-steps", p.equilibrate_steps, "steps at A")->capture_default_str();
  sub->add_option("--anneal-steps", p.anneal_steps, "steps of the anneal A -> B")->capture_default_str();
  sub->add_option("--path-steps", p.path_steps, "steps of each path's anneal from B")->capture_default_str();
  sub->add_option("--quench-steps", p.quench_steps, "steps of each path's final quench")->capture_default_str();
  sub->add_option("--scale", opt->scale, "multiplies every stage length (equilibrate, anneal, path, quench)")
      ->capture_default_str();
  sub->add_option("--record-every", p.record_every, "steps between samples (0: about 200 per stage)")
      ->capture_default_str();
  sub->add_option("--dt", p.dt, "sampler time step (clamped by the curvature bound)")->capture_default_str();
  sub->add_option("--gamma", p.gamma, "Langevin friction per unit mass")->capture_default_str();
  sub->add_option("--quench-gamma", p.quench_gamma, "friction during the final quench (0: --gamma)")
      ->capture_default_str();
  sub->add_option("--minimize-steps", p.minimize_steps,
                  "after each path's quench, FIRE to the nearest minimum of E for at most this many steps (0: off)")
      ->capture_default_str();
  sub->add_option("--dt-safety", p.dt_safety, "step <= dt_safety / sqrt(curvature bound); 0: no clamp")
      ->capture_default_str();
  sub->add_option("--seed", p.seed, "noise seed (route 2 uses seed + 1, the replica of route 1 seed + 2)")
      ->capture_default_str();
  auto* modulus = sub->add_option("--shear-modulus", p.shear_modulus,
                                  "shear modulus G of the Hertz law (default: the input file's, else 1)");
  auto* poisson = sub->add_option("--poisson-ratio", p.poisson_ratio,
                                  "Poisson ratio of the Hertz law (default: the input file's, else 0.2)");
  sub->add_option("--blocked-tolerance", p.blocked_tolerance, "blocked: max|F_a| / <f> <= this")
      ->capture_default_str();
  sub->add_flag("!--no-scan", p.scan, "skip the T* scan (T_Edw then from paths 1-3 only)");
  sub->add_option("--scan-points", p.scan_points, "T* endpoints T_dyn * factor^u, u in linspace(-1, 1)")
      ->capture_default_str();
  sub->add_option("--scan-factor", p.scan_factor, "largest scan endpoint / T_dyn")->capture_default_str();
  sub->add_flag("!--no-second-route", p.second_route,
                "skip the second route A -> (T_dyn, T_aux -> 0) and the replica of route 1");
  edwards::cli::add_run_options(sub, p.checkpoint, opt->restart, p.control, p.health);
  sub->add_flag("!--no-figures", opt->figures, "do not draw the PNG figures");
  return [opt, modulus, poisson] {
    if (!(opt->scale > 0.0 && std::isfinite(opt->scale)))
      throw std::invalid_argument(fmt::format("anneal: scale = {} is out of range; accepted: finite, > 0", opt->scale));
    for (auto* steps : {&opt->p.equilibrate_steps, &opt->p.anneal_steps, &opt->p.path_steps, &opt->p.quench_steps})
      *steps = std::max<std::uint64_t>(2, static_cast<std::uint64_t>(std::llround(opt->scale * double(*steps))));
    const auto start = edwards::io::read_packing(opt->input);
    // The contact law the sheared state was made with, unless given.
    const auto recorded = [&](const char* name, double& into, const CLI::Option* given) {
      if (given->count() > 0) return;
      if (const auto* v = start.meta.find(name))
        if (const auto* d = std::get_if<double>(v)) into = *d;
    };
    recorded("shear_modulus", opt->p.shear_modulus, modulus);
    recorded("poisson_ratio", opt->p.poisson_ratio, poisson);
    if (const auto* mu = start.meta.find("friction"); mu && std::holds_alternative<double>(*mu) && std::get<double>(*mu) > 0.0)
      fmt::print(stderr, "anneal: WARNING: {} was sheared with friction mu = {}; the auxiliary model is frictionless "
                 "(PHYSICS.md section 6), so its blocked states are not those of that shear\n",
                 opt->input, std::get<double>(*mu));
    const std::string ref_path = opt->reference.empty() ? opt->input : opt->reference;
    const auto reference =
        edwards::read_shear_reference(ref_path, opt->p.reference_batches, opt->p.reference_skip, opt->force_index);
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "anneal");
    meta.set("input", opt->input).set("reference_force", static_cast<std::int64_t>(opt->force_index));
    meta.set("scale", opt->scale);
    if (opt->p.t_dyn == 0.0 && !(reference.t_dyn.value > 0.0)) {
      // A short or noisy fdt run (e.g. `reproduce --quick`) can give no usable T_dyn. The run goes
      // on with the paper's value, loudly, rather than failing a whole pipeline.
      opt->p.t_dyn = 2.8e-5;
      fmt::print(stderr, "anneal: WARNING: {} has no usable T_dyn; the endpoints use the paper's T_dyn = 2.8e-5\n",
                 ref_path);
      meta.set("t_dyn_fallback", "reference T_dyn unusable; paper value 2.8e-5 used");
    }
    const auto summary = opt->restart.empty() ? edwards::run_anneal(start, reference, opt->p, meta)
                                              : edwards::resume_anneal(opt->restart, reference, opt->p, meta);
    fmt::print("{}", edwards::format_summary(summary));
    fmt::print("  output          {}\n", opt->p.output);
    if (opt->figures && !summary.interrupted) edwards::cli::draw_figures("anneal", opt->p.output);
    for (const auto& r : summary.paths)
      if (!r.report.blocked())
        fmt::print("  WARNING: {} did not end blocked (max|F_a|/<f> = {:.3e} > {:g})\n", r.name,
                   r.report.max_force_ratio, r.report.tolerance);
    return summary.interrupted ? edwards::run_control::interrupted_exit_code() : 0;
  };
}}};

}  // namespace
