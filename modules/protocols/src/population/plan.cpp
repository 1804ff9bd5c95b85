// The population experiment's plan: starts, endpoints, stages, and the initial replicas.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

#include "detail.hpp"
#include "edwards/core/parallel.hpp"
#include "edwards/core/rng.hpp"

namespace edwards::population_detail {

namespace {

stage_t make_stage(std::string name, std::uint64_t duration, schedule t_star, schedule t_aux) {
  stage_t st;
  st.name = std::move(name);
  st.duration = duration;
  st.parameters.emplace("T_star", std::move(t_star));
  st.parameters.emplace("T_aux", std::move(t_aux));
  return st;
}

schedule ramp(double from, double to, std::uint64_t duration) {
  if (from == to) return constant_schedule(from);
  return geometric_schedule(from, to, static_cast<double>(duration));
}

}  // namespace

std::vector<endpoint_plan> make_endpoints(const population_parameters& p, double t_dyn) {
  std::vector<endpoint_plan> e;
  for (std::size_t k = 0; k < p.curve_points; ++k) {
    const double u = -1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(p.curve_points - 1);
    const std::string centre = p.curve_centre == 1.0 ? "" : fmt::format("{:g} x ", p.curve_centre);
    e.push_back({fmt::format("curve{}", k + 1), fmt::format("T* -> T_dyn x {}{:g}^{:+.2f}", centre, p.curve_span, u),
                 t_dyn * p.curve_centre * std::pow(p.curve_span, u), true,
                 p.curve_from != "B"});  // from A (or the melt, A there)
  }
  if (p.paper_paths) {
    e.push_back({"path2", fmt::format("T* -> T_dyn / {:g} (paper path 2)", p.path2_factor), t_dyn / p.path2_factor, false, false});
    e.push_back({"path3", "T* held at T*_B (paper path 3)", p.t_star_b, false, false});
  }
  return e;
}

std::vector<std::string> make_starts(const population_parameters& p) {
  if (p.start == "both") return {"random", "shear"};
  return {p.start};
}

bool trunk_reaches_b(const population_parameters& p) { return p.curve_from != "melt"; }

point_temperatures point_a(const population_parameters& p) {
  if (p.curve_from == "melt") return {p.t_melt, p.t_melt};  // A is the melt itself
  return {p.t_star_a, p.t_aux_a};
}

trunk_plan make_trunk(const population_parameters& p, const std::string& start) {
  trunk_plan t;
  const auto a = point_a(p);
  // The random start melts first, unless A is the melt.
  if (start == "random" && trunk_reaches_b(p)) {
    t.stages.push_back(make_stage("melt", p.melt_steps, constant_schedule(p.t_melt), constant_schedule(p.t_melt)));
    t.stages.push_back(make_stage("melt_to_A", p.melt_to_a_steps, ramp(p.t_melt, a.t_star, p.melt_to_a_steps),
                                  ramp(p.t_melt, a.t_aux, p.melt_to_a_steps)));
  }
  t.hold_a = t.stages.size();
  t.stages.push_back(make_stage("hold_A", p.equilibrate_steps, constant_schedule(a.t_star), constant_schedule(a.t_aux)));
  if (!trunk_reaches_b(p)) return t;
  t.stages.push_back(make_stage("A_to_B", p.a_to_b_steps, ramp(a.t_star, p.t_star_b, p.a_to_b_steps),
                                ramp(a.t_aux, p.t_aux_b, p.a_to_b_steps)));
  t.stages.push_back(make_stage("hold_B", p.hold_b_steps, constant_schedule(p.t_star_b), constant_schedule(p.t_aux_b)));
  return t;
}

std::vector<stage_t> make_branch(const population_parameters& p, const endpoint_plan& e) {
  if (e.from_a) {
    const auto a = point_a(p);
    return {make_stage("A_to_" + e.name, p.path_steps, ramp(a.t_star, e.t_star, p.path_steps), constant_schedule(a.t_aux)),
            make_stage("T_aux_to_end_" + e.name, p.t_aux_ramp_steps, constant_schedule(e.t_star),
                       ramp(a.t_aux, p.t_aux_end, p.t_aux_ramp_steps)),
            make_stage("hold_" + e.name, p.hold_end_steps, constant_schedule(e.t_star), constant_schedule(p.t_aux_end))};
  }
  return {make_stage("B_to_" + e.name, p.path_steps, ramp(p.t_star_b, e.t_star, p.path_steps),
                     ramp(p.t_aux_b, p.t_aux_end, p.path_steps)),
          make_stage("hold_" + e.name, p.hold_end_steps, constant_schedule(e.t_star), constant_schedule(p.t_aux_end))};
}

stage_t make_quench(const population_parameters& p) {
  auto st = make_stage("quench", p.quench_steps, constant_schedule(p.quench_temperature),
                       constant_schedule(p.quench_temperature));
  st.parameters.emplace("gamma", constant_schedule(p.quench_gamma > 0.0 ? p.quench_gamma : p.gamma));
  return st;
}

std::uint64_t steps_of(const std::vector<stage_t>& stages) {
  std::uint64_t n = 0;
  for (const auto& s : stages) n += s.duration;
  return n;
}

std::uint64_t total_replica_steps(const population_parameters& p, const std::vector<endpoint_plan>& endpoints) {
  std::uint64_t branches = 0;
  for (const auto& e : endpoints) branches += steps_of(make_branch(p, e));
  std::uint64_t per_replica = 0;
  for (const auto& start : make_starts(p)) per_replica += steps_of(make_trunk(p, start).stages) + branches;
  return per_replica * p.replicas;
}

population_options options_of(const population_parameters& p) {
  population_options o;
  o.replicas = p.replicas;
  o.steps_per_level = p.steps_per_level;
  o.seed = p.seed;
  return o;
}

auxiliary_field make_field(const population_parameters& p) {
  auto field = auxiliary_field::from_material(p.shear_modulus, p.poisson_ratio);
  field.set_unbalanced_tolerance(p.blocked_tolerance);
  return field;
}

particle_state random_configuration(const particle_state& grains, const lees_edwards_box& box, std::uint64_t seed) {
  // Overlaps up to 0.45 of the smaller radius: random positions (a Poisson gas) would put some
  // pairs on top of each other, where the contact normal is undefined and Hertz forces diverge;
  // this cap keeps every pair separable and inside the health check's overlap bound (0.5 of the
  // smaller radius), while random sequential addition still succeeds at the packings' fractions
  // (the hard cores fill 0.64 x 0.77^3 ~ 0.29 of the volume, below its jamming limit 0.38).
  particle_state s = grains;
  const counter_rng rng(seed);
  std::uint64_t draw = 0;
  const double l = box.length();
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 1'000'000)
        throw std::invalid_argument("population: cannot place a random configuration at this packing fraction");
      const auto u = rng.uniform4(draw++, static_cast<std::uint64_t>(i), rng_stream::packing);
      const vec3 x(u.u[0] * l, u.u[1] * l, u.u[2] * l);
      bool free = true;
      for (Eigen::Index j = 0; j < i && free; ++j)
        free = box.minimum_image(vec3(x - s.x.col(j))).norm() >
               s.radius[i] + s.radius[j] - 0.45 * std::min(s.radius[i], s.radius[j]);
      if (free) {
        s.x.col(i) = x;
        break;
      }
    }
  }
  s.v.setZero();
  s.w.setZero();
  s.f.setZero();
  s.torque.setZero();
  s.image.setZero();
  return s;
}

namespace {

// A random configuration starts with overlaps up to 0.45 of a radius, far above any melt
// temperature: undamped, that energy turns into collisions that can push a pair beyond the
// health check's overlap bound before the bath takes it out. A short, heavily damped run at the
// melt temperature (friction 1 per unit time: a few steps' relaxation) drains it; it prepares
// the start, like the random placement, and is not part of the schedule (its steps are not
// counted). Then the replicas get the schedule's friction back and fresh Maxwell velocities.
void settle(std::vector<sampler>& reps, const population_parameters& p) {
  constexpr std::uint64_t settle_steps = 500;
  parallel_for(reps.size(), [&](std::size_t r) {
    auto& d = reps[r];
    d.set_parameter("gamma", 1.0);
    for (std::uint64_t k = 0; k < settle_steps; ++k) d.step();
    d.set_parameter("gamma", p.gamma);
    d.set_clock(0, 0.0);
    d.draw_velocities(d.parameters().seed);
  });
}

}  // namespace

std::vector<sampler> make_replicas(const population_parameters& p, const std::string& start,
                                   const io::loaded_packing& packing) {
  const auto trunk = make_trunk(p, start);
  const auto first = annealer::level_point(trunk.stages.front(), 0);
  std::vector<sampler> reps;
  reps.reserve(p.replicas);
  // Seeds: the start's own block of the seed space, so the two starts never share noise.
  const std::uint64_t base = population::replica_seed(p.seed, start == "random" ? 1 : 2, 0);
  for (std::size_t r = 0; r < p.replicas; ++r) {
    auxiliary_langevin_parameters lp;
    lp.t_star = first.at("T_star");
    lp.t_aux = first.at("T_aux");
    lp.dt = p.dt;
    lp.gamma = p.gamma;
    lp.dt_safety = p.dt_safety;
    lp.seed = population::replica_seed(base, 0, r);
    particle_state s = start == "random" ? random_configuration(packing.state, packing.box, lp.seed) : packing.state;
    reps.emplace_back(std::move(s), packing.box, make_field(p), lp);
    reps.back().set_clock(0, 0.0);
    reps.back().draw_velocities(lp.seed);
  }
  if (start == "random") settle(reps, p);
  return reps;
}

log_density_fn make_log_density(const population_parameters& p) {
  const double floor = p.t_aux_reweight;
  if (!p.reweight) return [](const sampler&, const parameter_point&) { return 0.0; };
  return [floor](const sampler& d, const parameter_point& at) {
    return -d.energy() / at.at("T_star") - d.e_block() / std::max(at.at("T_aux"), floor);
  };
}

}  // namespace edwards::population_detail
