// The anneal experiment's plan: its routes (paths from B, route 2, the replica), their recorders
// and stages, and the samplers they start from.
#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "detail.hpp"

namespace edwards::anneal_detail {

namespace {

const std::vector<std::string> record_columns = {"E",      "E_block", "unbalanced_fraction", "max_force_ratio",
                                                 "T_star", "T_aux",   "kinetic_temperature"};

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

stage_t a_to_b(const anneal_parameters& p, recorder& rec) {
  return make_stage(p, "anneal_A_to_B", p.anneal_steps, geometric_schedule(p.t_star_a, p.t_star_b, double(p.anneal_steps)),
                    geometric_schedule(p.t_aux_a, p.t_aux_b, double(p.anneal_steps)), rec);
}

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

recorder::recorder(const std::string& name, const std::string& what) : s{name, "", what, record_columns, {}, {}, {}} {}

void recorder::operator()(const sampler& d) {
  Eigen::RowVectorXd row(7);
  row << d.energy(), d.e_block(), d.field().unbalanced_fraction(), d.field().max_force_ratio(),
      d.parameter("T_star"), d.parameter("T_aux"), d.kinetic_temperature();
  s.append(static_cast<long long>(d.step_count()), d.time(), row);
}

anneal_run make_run(const anneal_parameters& p, double t_dyn) {
  anneal_run run;
  run.t_dyn = t_dyn;
  // The endpoints from B: the paper's three paths, then the scan (skipping repeats of path 1).
  run.routes = {
      {"path1", "T* -> T_dyn", t_dyn},
      {"path2", fmt::format("T* -> T_dyn / {:g}", p.path2_factor), t_dyn / p.path2_factor},
      {"path3", "T* held at T*_B", p.t_star_b},
  };
  if (p.scan)
    for (std::size_t k = 0; k < p.scan_points; ++k) {
      const double u = -1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(p.scan_points - 1);
      if (std::abs(u) < 1e-12) continue;
      run.routes.push_back({fmt::format("scan{}", k + 1), fmt::format("T* -> T_dyn * {:g}^{:+.2f}", p.scan_factor, u),
                            t_dyn * std::pow(p.scan_factor, u)});
    }
  run.from_b = run.routes.size();
  run.trunk_rec = std::make_unique<recorder>("trunk", "equilibration at A and anneal A -> B");
  for (const auto& plan : run.routes)
    run.recs.push_back(std::make_unique<recorder>(plan.name, plan.description + ", T_aux -> 0, quench"));
  // Route 2: from A straight to (T_dyn, t_aux_final), same total length, independent noise (seed
  // + 1); and route 1 (A -> B -> T_dyn) again from A with independent noise (seed + 2): the spread
  // of the final E between two runs of the same route, against which the two routes are compared.
  if (p.second_route) {
    run.routes.push_back({"route2", "from A straight to T_dyn (not via B)", t_dyn});
    run.recs.push_back(std::make_unique<recorder>("route2", "from A straight to T* = T_dyn, T_aux -> 0, quench"));
    const path_plan replica{"path1_replica", "route 1 again from A (A -> B -> T_dyn), independent noise", t_dyn};
    run.routes.push_back(replica);
    run.recs.push_back(std::make_unique<recorder>(replica.name, replica.description + ", T_aux -> 0, quench"));
  }
  return run;
}

anneal_stages make_stages(const anneal_parameters& p, const anneal_run& run) {
  anneal_stages st;
  auto& trunk = *run.trunk_rec;
  st.equilibrate = {make_stage(p, "equilibrate_A", p.equilibrate_steps, constant_schedule(p.t_star_a),
                               constant_schedule(p.t_aux_a), trunk)};
  st.a_to_b = {a_to_b(p, trunk)};
  for (std::size_t k = 0; k < run.routes.size(); ++k) {
    auto& rec = *run.recs[k];
    const auto& plan = run.routes[k];
    if (k < run.from_b) {
      st.routes.push_back(path_from_b(p, plan, rec));
    } else if (plan.name == "route2") {
      const double len = double(p.anneal_steps + p.path_steps);
      st.routes.push_back({make_stage(p, "anneal_A_to_end", p.anneal_steps + p.path_steps,
                                      geometric_schedule(p.t_star_a, run.t_dyn, len),
                                      geometric_schedule(p.t_aux_a, p.t_aux_final, len), rec),
                           make_quench(p, rec)});
    } else {
      auto stages = path_from_b(p, plan, rec);
      stages.insert(stages.begin(), a_to_b(p, rec));
      st.routes.push_back(std::move(stages));
    }
  }
  for (const auto& route : st.routes)
    for (const auto& s : route) st.total += s.duration;
  st.total += p.equilibrate_steps + p.anneal_steps;
  return st;
}

auxiliary_field make_field(const anneal_parameters& p) {
  auto field = auxiliary_field::from_material(p.shear_modulus, p.poisson_ratio);
  field.set_unbalanced_tolerance(p.blocked_tolerance);
  return field;
}

sampler route_start(const anneal_run& run, const anneal_parameters& p, std::size_t k) {
  if (k < run.from_b) return *run.trunk;  // a copy of B: common random numbers across the paths
  return reseeded(*run.at_a, p.seed + (run.routes[k].name == "route2" ? 1 : 2));
}

}  // namespace edwards::anneal_detail
