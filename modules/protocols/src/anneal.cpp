// The Edwards-temperature experiment: trunk A -> B, paths from B, second route, quench, report.
#include "edwards/protocols/anneal.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/core.h>

#include "edwards/analysis/annealing_scheduler.hpp"
#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "anneal_detail.hpp"

namespace edwards {

namespace {

void require(bool ok, const std::string& field, double value, const std::string& accepted) {
  if (!ok) throw std::invalid_argument(fmt::format("anneal: {} = {} is out of range; accepted: {}", field, value, accepted));
}
bool positive(double v) { return v > 0.0 && std::isfinite(v); }

using sampler = auxiliary_langevin;
using stage_t = stage<sampler>;

const std::vector<std::string> record_columns = {"E",      "E_block", "unbalanced_fraction", "max_force_ratio",
                                                 "T_star", "T_aux",   "kinetic_temperature"};

// A series recorded along one path (or the trunk), filled by the stages' on_record callbacks.
struct recorder {
  series s;
  explicit recorder(const std::string& name, const std::string& what)
      : s{name, "", what, record_columns, {}, {}, {}} {}
  void operator()(const sampler& d) {
    Eigen::RowVectorXd row(7);
    row << d.energy(), d.e_block(), d.field().unbalanced_fraction(), d.field().max_force_ratio(),
        d.parameter("T_star"), d.parameter("T_aux"), d.kinetic_temperature();
    s.append(static_cast<long long>(d.step_count()), d.time(), row);
  }
};

std::uint64_t record_interval(const anneal_parameters& p, std::uint64_t duration) {
  if (p.record_every > 0) return p.record_every;
  return std::max<std::uint64_t>(1, duration / 200);
}

stage_t make_stage(const anneal_parameters& p, std::string name, std::uint64_t duration, schedule t_star,
                   schedule t_aux, recorder& rec) {
  stage_t st;
  st.name = std::move(name);
  st.duration = duration;
  st.parameters.emplace("T_star", std::move(t_star));
  st.parameters.emplace("T_aux", std::move(t_aux));
  // Every n steps and at the stage's last step, so a stage's final state is always sampled.
  st.record = periodic(record_interval(p, duration)) || on(duration);
  st.on_record = [&rec](const sampler& d, const stage_t&, std::uint64_t) { rec(d); };
  return st;
}

// The final quench: T* = T_aux = quench_temperature, i.e. weights w_E = w_B = 1.
stage_t make_quench(const anneal_parameters& p, recorder& rec) {
  auto st = make_stage(p, "quench", p.quench_steps, constant_schedule(p.quench_temperature),
                       constant_schedule(p.quench_temperature), rec);
  st.parameters.emplace("gamma", constant_schedule(p.quench_gamma > 0.0 ? p.quench_gamma : p.gamma));
  return st;
}

// A ramp that is a constant when both ends agree (path 3 holds T*).
schedule ramp(double from, double to, double duration) {
  if (from == to) return constant_schedule(from);
  return geometric_schedule(from, to, duration);
}

struct path_plan {
  std::string name, description;
  double t_star_end;
};

// The stages of one path from B to its endpoint, ending with the quench.
std::vector<stage_t> path_from_b(const anneal_parameters& p, const path_plan& plan, recorder& rec) {
  std::vector<stage_t> path;
  if (p.path_order == "together") {
    path.push_back(make_stage(p, "anneal_B_to_end", p.path_steps, ramp(p.t_star_b, plan.t_star_end, double(p.path_steps)),
                              geometric_schedule(p.t_aux_b, p.t_aux_final, double(p.path_steps)), rec));
  } else {
    const auto first = std::clamp<std::uint64_t>(
        static_cast<std::uint64_t>(std::llround(p.t_star_fraction * double(p.path_steps))), 1, p.path_steps - 1);
    const auto second = p.path_steps - first;
    path.push_back(make_stage(p, "t_star_to_end", first, ramp(p.t_star_b, plan.t_star_end, double(first)),
                              constant_schedule(p.t_aux_b), rec));
    path.push_back(make_stage(p, "t_aux_to_final", second, constant_schedule(plan.t_star_end),
                              geometric_schedule(p.t_aux_b, p.t_aux_final, double(second)), rec));
  }
  path.push_back(make_quench(p, rec));
  return path;
}

// A sampler continuing from `from` (state, clock, parameters) with its own noise seed.
sampler reseeded(const sampler& from, std::uint64_t seed) {
  auto lp = from.parameters();
  lp.seed = seed;
  sampler d(from.state(), from.box(), from.field(), lp);
  d.set_clock(from.step_count(), from.time());
  return d;
}

}  // namespace

void anneal_parameters::validate() const {
  require(positive(t_star_a), "t_star_a", t_star_a, "finite, > 0");
  require(positive(t_aux_a), "t_aux_a", t_aux_a, "finite, > 0");
  require(positive(t_star_b), "t_star_b", t_star_b, "finite, > 0");
  require(positive(t_aux_b), "t_aux_b", t_aux_b, "finite, > 0");
  require(positive(t_aux_final) && t_aux_final <= t_aux_b, "t_aux_final", t_aux_final, "finite, (0, t_aux_b]");
  require(positive(quench_temperature), "quench_temperature", quench_temperature, "finite, > 0");
  require(t_dyn >= 0.0 && std::isfinite(t_dyn), "t_dyn", t_dyn, "finite, >= 0 (0: from the shear reference)");
  require(positive(path2_factor), "path2_factor", path2_factor, "finite, > 0");
  if (path_order != "together" && path_order != "t_star_first")
    throw std::invalid_argument("anneal: path_order = '" + path_order + "' is unknown; accepted: together, t_star_first");
  require(t_star_fraction > 0.0 && t_star_fraction < 1.0, "t_star_fraction", t_star_fraction, "(0, 1)");
  require(equilibrate_steps >= 1, "equilibrate_steps", static_cast<double>(equilibrate_steps), ">= 1");
  require(anneal_steps >= 1, "anneal_steps", static_cast<double>(anneal_steps), ">= 1");
  require(path_steps >= 2, "path_steps", static_cast<double>(path_steps), ">= 2");
  require(quench_steps >= 1, "quench_steps", static_cast<double>(quench_steps), ">= 1");
  require(positive(dt), "dt", dt, "finite, > 0");
  require(gamma >= 0.0 && std::isfinite(gamma), "gamma", gamma, "finite, >= 0");
  require(quench_gamma >= 0.0 && std::isfinite(quench_gamma), "quench_gamma", quench_gamma, "finite, >= 0 (0: gamma)");
  require(dt_safety >= 0.0 && std::isfinite(dt_safety), "dt_safety", dt_safety, "finite, >= 0");
  require(positive(shear_modulus), "shear_modulus", shear_modulus, "finite, > 0");
  require(poisson_ratio > -1.0 && poisson_ratio < 0.5, "poisson_ratio", poisson_ratio, "(-1, 0.5)");
  require(positive(blocked_tolerance) && blocked_tolerance < 1.0, "blocked_tolerance", blocked_tolerance, "(0, 1)");
  if (scan) {
    require(scan_points >= 2, "scan_points", static_cast<double>(scan_points), ">= 2 (with scan on)");
    require(positive(scan_factor) && scan_factor > 1.0, "scan_factor", scan_factor, "finite, > 1");
  }
  require(reference_batches >= 2, "reference_batches", static_cast<double>(reference_batches), ">= 2");
  require(reference_skip >= 0.0 && reference_skip < 1.0, "reference_skip", reference_skip, "[0, 1)");
  if (output.empty()) throw std::invalid_argument("anneal: output = '' is empty; accepted: a file path");
}

anneal_summary run_anneal(const io::loaded_packing& start, const shear_reference& reference,
                          const anneal_parameters& p, io::run_metadata meta) {
  p.validate();
  anneal_summary sum;
  sum.parameters = p;
  sum.reference = reference;
  sum.grains = start.state.size();
  sum.t_dyn = p.t_dyn > 0.0 ? estimate{p.t_dyn, 0.0} : reference.t_dyn;
  if (!(sum.t_dyn.value > 0.0))
    throw std::invalid_argument("anneal: t_dyn = 0 and the shear reference has no usable T_dyn (none, or a "
                                "combined value <= 0); accepted: give t_dyn > 0, or a reference file from `edwards fdt`");
  const double t_dyn = sum.t_dyn.value;

  // The endpoints from B: the paper's three paths, then the scan (skipping repeats of path 1).
  std::vector<path_plan> plans = {
      {"path1", "T* -> T_dyn", t_dyn},
      {"path2", fmt::format("T* -> T_dyn / {:g}", p.path2_factor), t_dyn / p.path2_factor},
      {"path3", "T* held at T*_B", p.t_star_b},
  };
  if (p.scan)
    for (std::size_t k = 0; k < p.scan_points; ++k) {
      const double u = -1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(p.scan_points - 1);
      if (std::abs(u) < 1e-12) continue;
      plans.push_back({fmt::format("scan{}", k + 1), fmt::format("T* -> T_dyn * {:g}^{:+.2f}", p.scan_factor, u),
                       t_dyn * std::pow(p.scan_factor, u)});
    }

  meta.subcommand = "anneal";
  meta.seed = p.seed;
  meta.set("t_star_a", p.t_star_a).set("t_aux_a", p.t_aux_a).set("t_star_b", p.t_star_b).set("t_aux_b", p.t_aux_b);
  meta.set("t_aux_final", p.t_aux_final).set("quench_temperature", p.quench_temperature);
  meta.set("t_dyn", t_dyn).set("t_dyn_error", sum.t_dyn.error).set("t_dyn_source", p.t_dyn > 0.0 ? "option" : "reference");
  meta.set("path2_factor", p.path2_factor).set("path_order", p.path_order).set("t_star_fraction", p.t_star_fraction);
  meta.set("equilibrate_steps", static_cast<std::int64_t>(p.equilibrate_steps));
  meta.set("anneal_steps", static_cast<std::int64_t>(p.anneal_steps));
  meta.set("path_steps", static_cast<std::int64_t>(p.path_steps));
  meta.set("quench_steps", static_cast<std::int64_t>(p.quench_steps));
  meta.set("record_every", static_cast<std::int64_t>(p.record_every));
  meta.set("dt", p.dt).set("gamma", p.gamma).set("quench_gamma", p.quench_gamma).set("dt_safety", p.dt_safety);
  meta.set("shear_modulus", p.shear_modulus).set("poisson_ratio", p.poisson_ratio);
  meta.set("blocked_tolerance", p.blocked_tolerance);
  meta.set("scan", static_cast<std::int64_t>(p.scan)).set("scan_points", static_cast<std::int64_t>(p.scan_points));
  meta.set("scan_factor", p.scan_factor).set("second_route", static_cast<std::int64_t>(p.second_route));
  meta.set("reference", reference.source).set("reference_batches", static_cast<std::int64_t>(p.reference_batches));
  meta.set("reference_skip", p.reference_skip);
  for (const auto& plan : plans) meta.set("endpoint_" + plan.name, plan.t_star_end);

  auxiliary_langevin_parameters lp;
  lp.t_star = p.t_star_a;
  lp.t_aux = p.t_aux_a;
  lp.dt = p.dt;
  lp.gamma = p.gamma;
  lp.dt_safety = p.dt_safety;
  lp.seed = p.seed;
  auto field = auxiliary_field::from_material(p.shear_modulus, p.poisson_ratio);
  field.set_unbalanced_tolerance(p.blocked_tolerance);
  sampler trunk(start.state, start.box, field, lp);
  trunk.set_clock(0, 0.0);
  trunk.draw_velocities(p.seed);  // the shear velocities are not those of the sampler

  const std::uint64_t path_total = p.path_steps + p.quench_steps;
  const std::uint64_t total = p.equilibrate_steps + p.anneal_steps + plans.size() * path_total +
                              (p.second_route ? 2 * (p.anneal_steps + path_total) : 0);
  run_control::install_signal_handlers();
  run_control::options copt = p.control;
  copt.label = "anneal";
  run_control control(copt, 0, total);
  std::uint64_t done = 0;
  annealing_scheduler<sampler> scheduler;
  scheduler.set_stop([&](const scheduler_position&) {
    control.report(++done, 0.0);
    return run_control::stop_requested();
  });

  io::trajectory_writer out(p.output, meta);
  std::vector<std::string> frame_names;
  auto append_frame = [&](const sampler& d, const std::string& name) {
    out.append(d.state(), d.box(), d.step_count(), d.time());
    frame_names.push_back(name);
    return static_cast<int>(frame_names.size()) - 1;
  };
  append_frame(trunk, "start");

  // Trunk: equilibrate at A, keep a copy (route 2 starts there), anneal to B.
  recorder trunk_rec("trunk", "equilibration at A and anneal A -> B");
  const std::vector<stage_t> equilibrate = {make_stage(p, "equilibrate_A", p.equilibrate_steps,
                                                       constant_schedule(p.t_star_a), constant_schedule(p.t_aux_a),
                                                       trunk_rec)};
  bool running = scheduler.run(trunk, equilibrate);
  sum.at_a = report_blocked_state(trunk.field());
  {
    // Equilibration check: halves of the stage, and E_block against equipartition.
    const auto n = trunk_rec.s.samples(), h = n / 2;
    if (h >= 2) {
      std::vector<double> e(trunk_rec.s.values.col(0).data(), trunk_rec.s.values.col(0).data() + n);
      sum.energy_a_first_half = mean_estimate(std::span<const double>(e.data(), static_cast<std::size_t>(h)));
      sum.energy_a_second_half =
          mean_estimate(std::span<const double>(e.data() + h, static_cast<std::size_t>(n - h)));
      const double eb = trunk_rec.s.values.col(1).tail(n - h).mean();
      sum.e_block_equipartition_a = eb / (1.5 * static_cast<double>(sum.grains) * p.t_aux_a);
    }
  }
  append_frame(trunk, "A");
  const sampler at_a = trunk;
  const std::vector<stage_t> a_to_b = {make_stage(p, "anneal_A_to_B", p.anneal_steps,
                                                  geometric_schedule(p.t_star_a, p.t_star_b, double(p.anneal_steps)),
                                                  geometric_schedule(p.t_aux_a, p.t_aux_b, double(p.anneal_steps)),
                                                  trunk_rec)};
  if (running) running = scheduler.run(trunk, a_to_b);
  sum.at_b = report_blocked_state(trunk.field());
  append_frame(trunk, "B");
  out.write_series(trunk_rec.s);

  // Paths from B. Recorders live in a deque-like vector of unique_ptr: stages hold references.
  std::vector<std::unique_ptr<recorder>> recs;
  std::vector<annealing_scheduler<sampler>::path_type> paths;
  for (const auto& plan : plans) {
    recs.push_back(std::make_unique<recorder>(plan.name, plan.description + ", T_aux -> 0, quench"));
    paths.push_back(path_from_b(p, plan, *recs.back()));
  }
  std::vector<sampler> finals;
  if (running) {
    finals = scheduler.run_paths(trunk, paths);
    running = finals.size() == plans.size() && scheduler.position().stage == paths.back().size();
  }
  std::vector<sampler> all_finals = finals;
  std::vector<path_plan> all_plans(plans.begin(), plans.begin() + static_cast<std::ptrdiff_t>(finals.size()));

  // Route 2: from A straight to (T_dyn, t_aux_final), same total length, independent noise (seed
  // + 1); and route 1 (A -> B -> T_dyn) again from A with independent noise (seed + 2): the spread
  // of the final E between two runs of the same route, against which the two routes are compared.
  std::vector<bool> fresh(all_finals.size(), false);  // not a copy of B: own clamp count
  if (p.second_route && running) {
    recs.push_back(std::make_unique<recorder>("route2", "from A straight to T* = T_dyn, T_aux -> 0, quench"));
    auto& rec = *recs.back();
    sampler r2 = reseeded(at_a, p.seed + 1);
    const double len = double(p.anneal_steps + p.path_steps);
    const std::vector<stage_t> route = {
        make_stage(p, "anneal_A_to_end", p.anneal_steps + p.path_steps, geometric_schedule(p.t_star_a, t_dyn, len),
                   geometric_schedule(p.t_aux_a, p.t_aux_final, len), rec),
        make_quench(p, rec)};
    running = scheduler.run(r2, route);
    all_finals.push_back(r2);
    all_plans.push_back({"route2", "from A straight to T_dyn (not via B)", t_dyn});
    fresh.push_back(true);
  }
  if (p.second_route && running) {
    const path_plan replica{"path1_replica", "route 1 again from A (A -> B -> T_dyn), independent noise", t_dyn};
    recs.push_back(std::make_unique<recorder>(replica.name, replica.description + ", T_aux -> 0, quench"));
    auto& rec = *recs.back();
    sampler r1 = reseeded(at_a, p.seed + 2);
    auto stages = path_from_b(p, replica, rec);
    stages.insert(stages.begin(), make_stage(p, "anneal_A_to_B", p.anneal_steps,
                                             geometric_schedule(p.t_star_a, p.t_star_b, double(p.anneal_steps)),
                                             geometric_schedule(p.t_aux_a, p.t_aux_b, double(p.anneal_steps)), rec));
    running = scheduler.run(r1, stages);
    all_finals.push_back(r1);
    all_plans.push_back(replica);
    fresh.push_back(true);
  }
  sum.interrupted = !running;

  for (std::size_t k = 0; k < all_finals.size(); ++k) {
    const auto& d = all_finals[k];
    const auto& rec = *recs[k];
    anneal_path_result r;
    r.name = all_plans[k].name;
    r.description = all_plans[k].description;
    r.t_star_end = all_plans[k].t_star_end;
    r.from_branch_point = r.name != "route2" && r.name != "path1_replica";
    r.replica = r.name == "path1_replica";
    // E at the last step before the quench (every stage records its final step).
    const auto before = static_cast<long long>(d.step_count() - p.quench_steps);
    const auto it = std::find(rec.s.step.begin(), rec.s.step.end(), before);
    r.energy_before_quench = it != rec.s.step.end() ? rec.s.values(it - rec.s.step.begin(), 0) : d.energy();
    r.report = report_blocked_state(d.field());
    r.z_score = reference.z_score(r.report.energy);
    r.percentile = reference.percentile(r.report.energy);
    r.frame = append_frame(d, r.name);
    // Copies of B carry the trunk's count; route 2 and the replica are fresh samplers.
    sum.clamped_steps += d.clamped_steps() - (fresh[k] ? 0 : trunk.clamped_steps());
    sum.paths.push_back(r);
  }
  for (const auto& rec : recs)
    if (rec->s.samples() > 0) out.write_series(rec->s);

  // T_Edw from every endpoint reached from B.
  {
    std::vector<double> ts, es, pre;
    std::vector<std::string> names;
    for (const auto& r : sum.paths)
      if (r.from_branch_point && !r.replica) {
        ts.push_back(r.t_star_end);
        es.push_back(r.report.energy);
        pre.push_back(r.energy_before_quench);
        names.push_back(r.name);
      }
    if (ts.size() >= 2) {
      sum.t_edw = find_edwards_temperature(ts, es, names, reference.energy_mean, sum.t_dyn);
      sum.t_edw_before_quench = find_edwards_temperature(ts, pre, names, reference.energy_mean, sum.t_dyn);
    }
    // Same-route spread: residual sd about a straight line in log T* over all endpoints from B.
    if (ts.size() >= 3) {
      std::vector<double> lx(ts.size());
      for (std::size_t k = 0; k < ts.size(); ++k) lx[k] = std::log10(ts[k]);
      const auto fit = fit_line(lx, es);
      sum.endpoint_scatter = std::sqrt(fit.chi2 / fit.dof);
    }
  }
  const auto find = [&](const std::string& name) -> const anneal_path_result* {
    for (const auto& r : sum.paths)
      if (r.name == name) return &r;
    return nullptr;
  };
  if (const auto *p1 = find("path1"), *r2 = find("route2"), *p1b = find("path1_replica"); p1 && r2 && p1b) {
    // One replica: |E1 - E1'| / sqrt(2) estimates the sd of the final E of one run (one degree of
    // freedom, so a rough scale); the scatter about the fit is used when it is larger.
    sum.has_route2 = true;
    sum.replica_spread = std::abs(p1->report.energy - p1b->report.energy) / std::sqrt(2.0);
    const double sd = std::max(sum.replica_spread, sum.endpoint_scatter);
    sum.path_independence = compare({r2->report.energy, sd}, {p1->report.energy, sd});
  }

  sum.clamped_steps += trunk.clamped_steps();
  sum.steps_total = done;
  sum.seconds = control.elapsed_seconds();
  anneal_detail::write_results(out, sum, frame_names);
  out.close();
  return sum;
}

}  // namespace edwards
