#pragma once
// Internal to the anneal experiment's sources: the run's state between two steps (what a
// checkpoint saves), its checkpoint glue and its results.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/analysis/annealing_scheduler.hpp"
#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "edwards/io/checkpoint.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/anneal.hpp"
#include "edwards/protocols/sheared_checkpoint.hpp"

namespace edwards::anneal_detail {

using sampler = auxiliary_langevin;
using stage_t = stage<sampler>;

// A series recorded along one path (or the trunk), filled by the stages' on_record callbacks.
struct recorder {
  series s;
  recorder(const std::string& name, const std::string& what);
  void operator()(const sampler& d);
};

struct path_plan {
  std::string name, description;
  double t_star_end;
};

// The phases, in order. `paths` runs the routes one after the other: those from B, then route2
// and path1_replica (from A).
enum class phase : std::uint64_t { equilibrate = 0, a_to_b = 1, paths = 2, done = 3 };

// Everything the experiment carries between two steps. The samplers have no hidden state
// (auxiliary_langevin.hpp), so state, box, parameters, clock and clamp count restore each one.
struct anneal_run {
  double t_dyn = 0.0;                      // the path-1 endpoint used
  std::vector<path_plan> routes;           // every path, in the order they run
  std::size_t from_b = 0;                  // routes[0, from_b) start from a copy of B
  phase at = phase::equilibrate;
  scheduler_position position;             // inside the phase; path = the route's index
  std::uint64_t done = 0;                  // steps taken in all
  std::optional<sampler> trunk;            // equilibration and A -> B; then B, the paths' start
  std::optional<sampler> at_a;             // the trunk at A: route2 and the replica start there
  std::optional<sampler> current;          // the route under way
  std::vector<sampler> finals;             // the final state of each finished route, in order
  std::vector<int> final_frames;           // their frames in the output
  std::unique_ptr<recorder> trunk_rec;     // behind pointers: the stages hold references
  std::vector<std::unique_ptr<recorder>> recs;  // parallel to routes
  std::vector<std::string> frame_names;
  // The equilibration check, computed when the equilibration ends (anneal_summary).
  estimate energy_a_first_half, energy_a_second_half;
  double e_block_equipartition_a = 0.0;

  // The sampler that steps in the current phase (the trunk between routes).
  [[nodiscard]] const sampler& active() const { return at == phase::paths && current ? *current : *trunk; }
};

// plan.cpp. The routes and their recorders (no samplers yet); t_dyn: the path-1 endpoint.
anneal_run make_run(const anneal_parameters& p, double t_dyn);

// The stage lists, built once per invocation: they hold references to the run's recorders.
struct anneal_stages {
  std::vector<stage_t> equilibrate, a_to_b;
  std::vector<std::vector<stage_t>> routes;  // parallel to anneal_run::routes
  std::uint64_t total = 0;                   // steps of the whole experiment
};
anneal_stages make_stages(const anneal_parameters& p, const anneal_run& run);
// The auxiliary field of every sampler: the Hertz law and the blocked tolerance.
auxiliary_field make_field(const anneal_parameters& p);
// The sampler route k starts from: a copy of B, or A with its own noise seed (route2: seed + 1,
// path1_replica: seed + 2).
sampler route_start(const anneal_run& run, const anneal_parameters& p, std::size_t k);

// checkpoint.cpp. The parameters a restart must repeat (t_dyn: the endpoint used).
restart_parameters restart_key(const anneal_parameters& p, double t_dyn);
// The run into the checkpoint: the active sampler as its state (what read_checkpoint validates),
// every sampler, series, the position and the output's frame names under "anneal.*".
void save_run(const anneal_run& run, io::checkpoint& c);
// Into `run` as made by the run's constructor (routes and recorders, no samplers yet).
void restore_run(anneal_run& run, const io::checkpoint& c, const auxiliary_field& field);

// results.cpp: the summary from the finished routes (all of them, or those finished
// before a stop) and the recorded series.
void summarize(const anneal_run& run, const anneal_parameters& p, const shear_reference& reference, anneal_summary& sum);

// output.cpp. Results as attributes under /results, the endpoint table /results/endpoints,
// the shear energy series "shear_energy"; frame_names lists the frames in order (attribute
// /results frames).
void write_results(io::trajectory_writer& out, const anneal_summary& sum, const std::vector<std::string>& frame_names);
// summary.json (docs/reference/summary.md): the headline numbers of /results.
void write_summary(const std::string& path, const anneal_summary& sum, const io::run_metadata& meta);

}  // namespace edwards::anneal_detail
