// `edwards population`: Edwards' measure by population annealing of the auxiliary model, from a
// random start and from the sheared state, with E_blocked(T*), its thermodynamic check and T_Edw.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "edwards/core/units.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/population.hpp"
#include "registry.hpp"
#include "run_options.hpp"

namespace {

struct population_cli {
  edwards::population_parameters p;
  std::string input = "fdt.h5";
  std::string reference;
  std::string shear_trajectory;
  int force_index = 0;
  double scale = 1.0;
  std::string restart;
  std::string units = "reduced";
};

// --units paper: the temperatures were given in the paper's units (R_u = R1 + R2, docs/units.md).
// T* is an energy (length^3 in units of G); T_aux is a force squared (length^4). The quench
// temperature is a numerical device (T* = T_aux, tiny) and is taken as given.
void to_reduced_units(population_cli& o) {
  const auto from = edwards::unit_system::named(o.units);
  const auto to = edwards::unit_system::large_radius();
  auto& p = o.p;
  const double energy = edwards::unit_system::convert(1.0, "temperature", from, to);
  const double force = edwards::unit_system::convert(1.0, "force", from, to);
  for (double* t : {&p.t_star_a, &p.t_star_b, &p.t_dyn}) *t *= energy;
  for (double* t : {&p.t_aux_a, &p.t_aux_b, &p.t_aux_end, &p.t_aux_reweight}) *t *= force * force;
  // t_melt is both T* and T_aux of the melt: an energy scale of the melted packing.
  p.t_melt *= energy;
  // The stress field multiplies a force moment (an energy).
  p.exchange_stress_field /= energy;
}

const edwards::cli::registrar population{{"population", 45, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<population_cli>();
  auto& p = opt->p;
  auto* sub = app.add_subcommand(
      "population", "Edwards' measure: population annealing of exp(-E/T* - E_block/T_aux) from a random and the "
                    "sheared start; E_blocked(T*), fluctuation check, T_Edw");
  sub->add_option("-i,--input", opt->input, "sheared state (and its cell): last frame of an `edwards fdt` file")
      ->capture_default_str();
  sub->add_option("--reference", opt->reference, "file with the shear energy series and T_dyn (default: the input)");
  sub->add_option("--reference-force", opt->force_index, "T_dyn from /results/f<index> of the reference")
      ->capture_default_str();
  sub->add_option("--reference-skip", p.reference_skip, "fraction of the shear energy series dropped as transient")
      ->capture_default_str();
  sub->add_option("-o,--output", p.output, "output HDF5 file; <output>.summary.json beside it")->capture_default_str();
  sub->add_option("--start", p.start, "random, shear, or both (the ergodicity test)")->capture_default_str();
  sub->add_option("--replicas", p.replicas, "population size R per start")->capture_default_str();
  sub->add_option("--steps-per-level", p.steps_per_level, "sampler steps between reweightings")->capture_default_str();
  sub->add_option("--units", opt->units,
                  "units of the temperatures given: reduced (R_u = R1) or paper (R_u = R1 + R2, docs/units.md)")
      ->capture_default_str();
  sub->add_option("--t-melt", p.t_melt, "random start: T* = T_aux while melting")->capture_default_str();
  sub->add_option("--t-star-a", p.t_star_a, "T* at A")->capture_default_str();
  sub->add_option("--t-aux-a", p.t_aux_a, "T_aux at A")->capture_default_str();
  sub->add_option("--t-star-b", p.t_star_b, "T* at the branch point B")->capture_default_str();
  sub->add_option("--t-aux-b", p.t_aux_b, "T_aux at B")->capture_default_str();
  sub->add_option("--t-aux-end", p.t_aux_end, "T_aux at the end of every branch (then the quench)")->capture_default_str();
  sub->add_option("--t-aux-reweight", p.t_aux_reweight,
                  "below this T_aux the reweighting leaves E_block out (its freeze-out; see docs/tutorial.md)")
      ->capture_default_str();
  sub->add_flag("!--no-reweight", p.reweight,
                "R independent runs of the schedule: no reweighting, no resampling (errors over independent replicas)");
  sub->add_option("--exchange-sweeps", p.exchange_sweeps,
                  "> 0: replica exchange over blocked states instead of the schedule (moves of x0 mapped to blocked "
                  "states by FIRE, swaps between the curve's T* levels; --replicas ladders per start)")
      ->capture_default_str();
  sub->add_option("--exchange-step", p.exchange_step, "replica exchange: Gaussian move of x0 per coordinate, in smaller radii")
      ->capture_default_str();
  sub->add_option("--exchange-burn-in", p.exchange_burn_in, "replica exchange: fraction of the sweeps before measuring")
      ->capture_default_str();
  sub->add_option("--exchange-radius", p.exchange_radius,
                  "replica exchange: > 0 confines x0 within this rms distance (smaller radii) of its own blocked state, "
                  "where FIRE's map is smooth; the chains start on their blocked states (0: x0 anywhere)")
      ->capture_default_str();
  sub->add_option("--exchange-move", p.exchange_move,
                  "replica exchange: walk (a Gaussian step of every grain of x0), grain (of one grain, chosen uniformly), grains "
                  "(a trial of m single-grain moves, each kept within the overlap cap, then one FIRE; m adapts per level "
                  "during the burn-in: many at hot levels) or ball (x0 uniform in the --exchange-radius ball about "
                  "its blocked state: one trial crosses the ball; needs --exchange-radius > 0)")
      ->capture_default_str();
  sub->add_option("--exchange-stress-field", p.exchange_stress_field,
                  "replica exchange: h of the prior exp(h tau), tau = -sigma_yz V the blocked state's yz force moment "
                  "(1 / energy; > 0 favours states stressed as the shear's; 0: off)")
      ->capture_default_str();
  sub->add_option("--quench-temperature", p.quench_temperature, "T* = T_aux of the final quench")->capture_default_str();
  sub->add_option("--t-dyn", p.t_dyn, "T_dyn: the T* curve is laid out around it (0: T_dyn of the reference file)")->capture_default_str();
  sub->add_option("--curve-points", p.curve_points, "endpoints T_dyn x centre x span^u, u evenly in [-1, 1]")->capture_default_str();
  sub->add_option("--curve-span", p.curve_span, "largest curve endpoint / its centre")->capture_default_str();
  sub->add_option("--curve-centre", p.curve_centre,
                  "the curve's geometric centre / T_dyn: endpoints T_dyn x centre x span^u (1: centred on T_dyn)")
      ->capture_default_str();
  sub->add_option("--curve-from", p.curve_from,
                  "A: the curve's branches leave from A (T* set, then T_aux -> 0 at fixed T*); B: from B, like the paper's paths; "
                  "melt: from the melt (A = T* = T_aux = t_melt, both starts melted; needs --no-paper-paths)")
      ->capture_default_str();
  sub->add_option("--t-aux-ramp-steps", p.t_aux_ramp_steps, "branches from A: steps of the ramp T_aux_A -> t_aux_end")
      ->capture_default_str();
  sub->add_flag("!--no-paper-paths", p.paper_paths, "skip the paper's paths 2 (T_dyn / 8.2) and 3 (T* held at T*_B)");
  sub->add_option("--path2-factor", p.path2_factor, "path-2 endpoint is T_dyn / factor")->capture_default_str();
  sub->add_option("--melt-steps", p.melt_steps, "random start: steps at t_melt")->capture_default_str();
  sub->add_option("--melt-to-a-steps", p.melt_to_a_steps, "random start: steps from t_melt to A")->capture_default_str();
  sub->add_option("--equilibrate-steps", p.equilibrate_steps, "steps held at A")->capture_default_str();
  sub->add_option("--a-to-b-steps", p.a_to_b_steps, "steps of the anneal A -> B")->capture_default_str();
  sub->add_option("--hold-b-steps", p.hold_b_steps, "steps held at B")->capture_default_str();
  sub->add_option("--path-steps", p.path_steps, "steps of each branch from B (from A: of its T* ramp)")->capture_default_str();
  sub->add_option("--hold-end-steps", p.hold_end_steps, "steps held at each branch's end")->capture_default_str();
  sub->add_option("--quench-steps", p.quench_steps, "steps of each replica's final quench")->capture_default_str();
  sub->add_option("--scale", opt->scale, "multiplies every stage length")->capture_default_str();
  sub->add_option("--dt", p.dt, "sampler time step (clamped by the curvature bound)")->capture_default_str();
  sub->add_option("--gamma", p.gamma, "Langevin friction per unit mass")->capture_default_str();
  sub->add_option("--quench-gamma", p.quench_gamma, "friction during the quench (0: --gamma)")->capture_default_str();
  sub->add_option("--minimize-steps", p.minimize_steps,
                  "after the quench, FIRE to the nearest minimum of E for at most this many steps (0: off)")
      ->capture_default_str();
  sub->add_option("--dt-safety", p.dt_safety, "step <= dt_safety / sqrt(curvature bound); 0: no clamp")
      ->capture_default_str();
  sub->add_option("--seed", p.seed, "seed of the replicas' noise, random starts and resampling")->capture_default_str();
  auto* modulus = sub->add_option("--shear-modulus", p.shear_modulus, "G of the Hertz law (default: the input's)");
  auto* poisson = sub->add_option("--poisson-ratio", p.poisson_ratio, "Poisson ratio (default: the input's)");
  sub->add_option("--blocked-tolerance", p.blocked_tolerance, "blocked: max|F_a| / <f> <= this")->capture_default_str();
  sub->add_flag("!--no-hessian", p.hessian,
                "skip ln |det' H| of the quenched states (and the flat-measure curve; saves 0.1-0.2 s per state)");
  sub->add_option("--bootstrap", p.bootstrap_resamples, "bootstrap resamples over families")->capture_default_str();
  sub->add_option("--shear-frames", p.shear_frames,
                  "frames of the input quenched to the shear's inherent structures (E, pressure, z, P(f) against the "
                  "endpoints; 0: none)")
      ->capture_default_str();
  sub->add_option("--shear-trajectory", opt->shear_trajectory,
                  "trajectory whose frames give the shear's inherent structures and the sheared start's x0 (default: "
                  "the input; an `edwards shear` run with --frame-strain gives many independent frames)")
      ->check(CLI::ExistingFile);
  sub->add_option("--shear-after-strain", p.shear_after_strain,
                  "leave out the frames within this strain of the trajectory's first (the shear's transient)")
      ->capture_default_str();
  edwards::cli::add_run_options(sub, p.checkpoint, opt->restart, p.control, p.health);
  return [opt, modulus, poisson] {
    if (!(opt->scale > 0.0 && std::isfinite(opt->scale)))
      throw std::invalid_argument(fmt::format("population: scale = {} is out of range; accepted: finite, > 0", opt->scale));
    auto& q = opt->p;
    to_reduced_units(*opt);
    for (auto* steps : {&q.melt_steps, &q.melt_to_a_steps, &q.equilibrate_steps, &q.a_to_b_steps, &q.hold_b_steps,
                        &q.path_steps, &q.hold_end_steps, &q.quench_steps, &q.t_aux_ramp_steps})
      *steps = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(opt->scale * double(*steps))));
    const auto start = edwards::io::read_packing(opt->input);
    q.shear_trajectory = !opt->shear_trajectory.empty() ? opt->shear_trajectory : q.shear_frames > 0 ? opt->input : "";
    const auto recorded = [&](const char* name, double& into, const CLI::Option* given) {
      if (given->count() > 0) return;
      if (const auto* v = start.meta.find(name))
        if (const auto* d = std::get_if<double>(v)) into = *d;
    };
    recorded("shear_modulus", q.shear_modulus, modulus);
    recorded("poisson_ratio", q.poisson_ratio, poisson);
    const std::string ref_path = opt->reference.empty() ? opt->input : opt->reference;
    const auto reference = edwards::read_shear_reference(ref_path, q.reference_batches, q.reference_skip, opt->force_index);
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "population");
    meta.set("input", opt->input).set("reference_force", static_cast<std::int64_t>(opt->force_index));
    meta.set("scale", opt->scale).set("input_units", opt->units);
    if (q.t_dyn == 0.0 && !(reference.t_dyn.value > 0.0))
      throw std::invalid_argument(fmt::format("population: t_dyn = 0 and {} has no usable T_dyn; accepted: --t-dyn > 0, "
                                              "or a reference from `edwards fdt` that resolved T_dyn",
                                              ref_path));
    const auto summary = opt->restart.empty() ? edwards::run_population(start, reference, q, meta)
                                              : edwards::resume_population(opt->restart, reference, q, meta);
    fmt::print("{}", edwards::format_summary(summary));
    fmt::print("  output          {} (summary: {})\n", q.output, edwards::population_summary_path(q.output));
    return summary.interrupted ? edwards::run_control::interrupted_exit_code() : 0;
  };
}}};

}  // namespace
