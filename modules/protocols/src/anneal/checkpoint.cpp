// Checkpoint glue of the anneal experiment: the samplers, the recorders' series, the phase and
// the scheduler's position, under "anneal.*" in the checkpoint's blobs (sheared_checkpoint.hpp
// stores the parameters and reads the archive).
#include <stdexcept>

#include <fmt/core.h>

#include "detail.hpp"
#include "../sampler_archive.hpp"

namespace edwards::anneal_detail {

namespace {

std::string series_key(std::size_t k) { return fmt::format("anneal.series.{}", k); }

}  // namespace

restart_parameters restart_key(const anneal_parameters& p, double t_dyn) {
  restart_parameters r;
  r.push_back({"t_star_a", "--t-star-a", p.t_star_a});
  r.push_back({"t_aux_a", "--t-aux-a", p.t_aux_a});
  r.push_back({"t_star_b", "--t-star-b", p.t_star_b});
  r.push_back({"t_aux_b", "--t-aux-b", p.t_aux_b});
  r.push_back({"t_aux_final", "--t-aux-final", p.t_aux_final});
  r.push_back({"quench_temperature", "--quench-temperature", p.quench_temperature});
  r.push_back({"t_dyn", "--t-dyn, or the T_dyn of --reference", t_dyn});
  r.push_back({"path2_factor", "--path2-factor", p.path2_factor});
  r.push_back({"path_order", "--path-order", p.path_order});
  r.push_back({"t_star_fraction", "--t-star-fraction", p.t_star_fraction});
  r.push_back({"equilibrate_steps", "--equilibrate-steps, times --scale", static_cast<std::int64_t>(p.equilibrate_steps)});
  r.push_back({"anneal_steps", "--anneal-steps, times --scale", static_cast<std::int64_t>(p.anneal_steps)});
  r.push_back({"path_steps", "--path-steps, times --scale", static_cast<std::int64_t>(p.path_steps)});
  r.push_back({"quench_steps", "--quench-steps, times --scale", static_cast<std::int64_t>(p.quench_steps)});
  r.push_back({"record_every", "--record-every", static_cast<std::int64_t>(p.record_every)});
  r.push_back({"dt", "--dt", p.dt});
  r.push_back({"gamma", "--gamma", p.gamma});
  r.push_back({"quench_gamma", "--quench-gamma", p.quench_gamma});
  r.push_back({"minimize_steps", "--minimize-steps", static_cast<std::int64_t>(p.minimize_steps)});
  r.push_back({"dt_safety", "--dt-safety", p.dt_safety});
  r.push_back({"seed", "--seed", static_cast<std::int64_t>(p.seed)});
  r.push_back({"shear_modulus", "--shear-modulus, or the input file's", p.shear_modulus});
  r.push_back({"poisson_ratio", "--poisson-ratio, or the input file's", p.poisson_ratio});
  r.push_back({"blocked_tolerance", "--blocked-tolerance", p.blocked_tolerance});
  r.push_back({"scan", "--no-scan", static_cast<std::int64_t>(p.scan)});
  r.push_back({"scan_points", "--scan-points", static_cast<std::int64_t>(p.scan_points)});
  r.push_back({"scan_factor", "--scan-factor", p.scan_factor});
  r.push_back({"second_route", "--no-second-route", static_cast<std::int64_t>(p.second_route)});
  return r;
}

void save_run(const anneal_run& run, io::checkpoint& c) {
  const auto& d = run.active();
  c.state = d.state();
  c.box = d.box();
  c.step = d.step_count();
  c.time = d.time();
  c.dt = d.parameters().dt;
  c.seed = d.parameters().seed;
  archive a;
  a.put_integers("anneal.position",
                 {static_cast<std::int64_t>(run.at), static_cast<std::int64_t>(run.position.path),
                  static_cast<std::int64_t>(run.position.stage), static_cast<std::int64_t>(run.position.local_step),
                  static_cast<std::int64_t>(run.done), static_cast<std::int64_t>(run.finals.size()),
                  run.at_a ? 1 : 0, run.current ? 1 : 0});
  save_sampler(*run.trunk, a, "anneal.trunk");
  if (run.at_a) save_sampler(*run.at_a, a, "anneal.at_a");
  if (run.current) save_sampler(*run.current, a, "anneal.current");
  for (std::size_t k = 0; k < run.finals.size(); ++k) save_sampler(run.finals[k], a, fmt::format("anneal.final.{}", k));
  a.put_integers("anneal.final_frames", {run.final_frames.begin(), run.final_frames.end()});
  Eigen::MatrixXd eq(1, 5);
  eq << run.energy_a_first_half.value, run.energy_a_first_half.error, run.energy_a_second_half.value,
      run.energy_a_second_half.error, run.e_block_equipartition_a;
  a.put("anneal.equilibration", std::move(eq));
  a.put_series("anneal.series.trunk", run.trunk_rec->s);
  for (std::size_t k = 0; k < run.recs.size(); ++k) a.put_series(series_key(k), run.recs[k]->s);
  std::string names;
  for (const auto& f : run.frame_names) names += (names.empty() ? "" : "\n") + f;
  a.put("anneal.frame_names", names);
  put_archive(c, a);
}

void restore_run(anneal_run& run, const io::checkpoint& c, const auxiliary_field& field) {
  const archive a = archive_of(c);
  const auto pos = a.get_integers("anneal.position");
  if (pos.size() != 8) throw std::invalid_argument("checkpoint: anneal.position has the wrong length");
  for (const auto v : pos)
    if (v < 0) throw std::invalid_argument("checkpoint: anneal.position holds a negative count");
  const auto u = [&](std::size_t k) { return static_cast<std::uint64_t>(pos[k]); };
  if (u(0) > static_cast<std::uint64_t>(phase::done) || u(1) >= std::max<std::size_t>(run.routes.size(), 1) ||
      u(5) > run.routes.size())
    throw std::invalid_argument(fmt::format("checkpoint: anneal.position (phase {}, path {}, {} finished) is outside "
                                            "the experiment's {} paths",
                                            u(0), u(1), u(5), run.routes.size()));
  run.at = static_cast<phase>(u(0));
  run.position = {u(1), u(2), u(3)};
  run.done = u(4);
  run.trunk.emplace(restore_sampler(a, "anneal.trunk", c.state, field));
  if (pos[6]) run.at_a.emplace(restore_sampler(a, "anneal.at_a", c.state, field));
  if (pos[7]) run.current.emplace(restore_sampler(a, "anneal.current", c.state, field));
  for (std::size_t k = 0; k < u(5); ++k)
    run.finals.push_back(restore_sampler(a, fmt::format("anneal.final.{}", k), c.state, field));
  for (const auto f : a.get_integers("anneal.final_frames")) run.final_frames.push_back(static_cast<int>(f));
  if (run.final_frames.size() != run.finals.size())
    throw std::invalid_argument("checkpoint: anneal.final_frames does not list one frame per finished path");
  const auto& eq = a.matrix("anneal.equilibration", 1, 5);
  run.energy_a_first_half = {eq(0, 0), eq(0, 1)};
  run.energy_a_second_half = {eq(0, 2), eq(0, 3)};
  run.e_block_equipartition_a = eq(0, 4);
  run.trunk_rec->s = a.get_series("anneal.series.trunk", run.trunk_rec->s.name);
  for (std::size_t k = 0; k < run.recs.size(); ++k) run.recs[k]->s = a.get_series(series_key(k), run.recs[k]->s.name);
  run.frame_names.clear();
  const auto& names = a.string("anneal.frame_names");
  for (std::size_t b = 0; b <= names.size();) {
    const auto e = std::min(names.find('\n', b), names.size());
    run.frame_names.push_back(names.substr(b, e - b));
    b = e + 1;
  }
}

}  // namespace edwards::anneal_detail
