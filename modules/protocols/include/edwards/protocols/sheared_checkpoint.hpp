#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "edwards/io/checkpoint.hpp"
#include "edwards/observables/archive.hpp"
#include "edwards/protocols/sheared_system.hpp"

namespace edwards {

// Checkpoint glue of the sheared runs (shear, fdt): a sheared_dynamics, observables (through an
// archive) and the parameters a restart must repeat.
//
// A dynamics is saved between steps with its forces, torques and force totals as they are, and
// restored without evaluating the field. An evaluation would not reproduce them: the saved
// forces were computed at the half-kicked velocities, and an evaluation advances the tangential
// springs (without the idempotent re-evaluation of the same step, a second time). Restoring
// saved forces is right whether or not the field re-evaluates a step idempotently.

// Contact histories <-> the checkpoint's pairs x 3 matrix (empty for laws without history).
template <contact_law Law>
Eigen::MatrixXd history_matrix(const std::vector<typename Law::history>& h) {
  if constexpr (!Law::has_history) {
    return Eigen::MatrixXd(0, 3);
  } else {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(h.size()), 3);
    for (std::size_t k = 0; k < h.size(); ++k) m.row(static_cast<Eigen::Index>(k)) = h[k].xi.transpose();
    return m;
  }
}

template <contact_law Law>
std::vector<typename Law::history> histories_from(const Eigen::MatrixXd& m, std::size_t pairs, const std::string& key) {
  std::vector<typename Law::history> h(Law::has_history ? pairs : 0);
  if constexpr (Law::has_history) {
    if (static_cast<std::size_t>(m.rows()) != pairs || m.cols() != 3)
      throw std::invalid_argument(key + ": " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
                                  " contact histories for " + std::to_string(pairs) +
                                  " listed pairs; accepted: pairs x 3 (was the checkpoint written by a frictionless run?)");
    for (std::size_t k = 0; k < pairs; ++k) h[k].xi = m.row(static_cast<Eigen::Index>(k)).transpose();
  } else if (m.rows() != 0) {
    throw std::invalid_argument(key + ": " + std::to_string(m.rows()) +
                                " contact histories, but this contact law has none (was the checkpoint written by a "
                                "frictional run?)");
  }
  return h;
}

// Force totals and the perturbing force, as small matrices.
// A state's kinematics under key (key.x, .v, .w, .f, .torque, .image: 3 x N each, doubles as
// they are), and back onto a state of the same grains.
void save_kinematics(const particle_state& s, archive& a, const std::string& key);
void restore_kinematics(particle_state& s, const archive& a, const std::string& key);
Eigen::MatrixXd totals_matrix(const force_totals& t);
force_totals totals_from(const Eigen::MatrixXd& m, const std::string& key);
void save_perturbation(const perturbation_force& f, archive& a, const std::string& key);
void restore_perturbation(perturbation_force& f, const archive& a, const std::string& key);

// The checkpoint's blobs and strings as an archive, and back (merged into what is there).
archive archive_of(const io::checkpoint& c);
void put_archive(io::checkpoint& c, const archive& a);

// The primary dynamics: into the checkpoint's state, box, clock, neighbour list and histories
// (what read_checkpoint validates, and what read_packing reads back as a packing), plus blobs
// key.totals and key.perturbation.
template <contact_law Law>
void save_dynamics(const sheared_dynamics<Law>& md, io::checkpoint& c, const std::string& key = "md") {
  c.state = md.state();
  c.box = md.box();
  c.step = md.step_count();
  c.time = md.time();
  c.dt = md.dt();
  c.neighbors = contacts_of(md).list().save();
  c.contact_history = history_matrix<Law>(contacts_of(md).histories());
  archive a;
  a.put(key + ".totals", totals_matrix(md.totals()));
  save_perturbation(std::get<1>(md.field().fields), a, key + ".perturbation");
  put_archive(c, a);
}

template <contact_law Law>
sheared_dynamics<Law> restore_dynamics(const io::checkpoint& c, const Law& law, const std::string& key = "md") {
  if (!(c.dt > 0.0)) throw std::invalid_argument("checkpoint: dt = " + std::to_string(c.dt) + "; accepted: > 0");
  // The constructor evaluates the forces once; that evaluation is discarded below.
  auto md = make_sheared_dynamics(c.state, c.box, law, c.dt);
  md.set_clock(c.step, c.time);
  neighbor_list list(c.neighbors.skin);
  list.restore(c.neighbors);
  const auto pairs = list.pair_count();
  contacts_of(md).restore(std::move(list), histories_from<Law>(c.contact_history, pairs, "/contacts/history"));
  md.state().f = c.state.f;
  md.state().torque = c.state.torque;
  const archive a = archive_of(c);
  md.restore_totals(totals_from(a.matrix(key + ".totals"), key + ".totals"));
  restore_perturbation(perturbation_of(md), a, key + ".perturbation");
  return md;
}

// A second dynamics of the same grains (fdt's perturbed branch): what differs, under key.
template <contact_law Law>
void save_dynamics(const sheared_dynamics<Law>& md, archive& a, const std::string& key) {
  save_kinematics(md.state(), a, key);
  Eigen::MatrixXd scalars(1, 6);
  scalars << md.box().length(), md.box().shear_rate(), md.box().strain(), md.time(), md.dt(),
      contacts_of(md).list().save().skin;
  a.put(key + ".scalars", std::move(scalars));
  a.put_integers(key + ".step", {static_cast<std::int64_t>(md.step_count())});
  const auto nl = contacts_of(md).list().save();
  a.put_integers(key + ".list.row_start", {nl.row_start.begin(), nl.row_start.end()});
  a.put_integers(key + ".list.neighbors", {nl.neighbors.begin(), nl.neighbors.end()});
  a.put(key + ".list.positions_at_build", Eigen::MatrixXd(nl.positions_at_build));
  Eigen::MatrixXd build(1, 3);
  build << nl.strain_at_build, nl.length_at_build, nl.reach_at_build;
  a.put(key + ".list.build", std::move(build));
  a.put_integers(key + ".list.builds", {static_cast<std::int64_t>(nl.builds)});
  a.put(key + ".history", history_matrix<Law>(contacts_of(md).histories()));
  a.put(key + ".totals", totals_matrix(md.totals()));
  save_perturbation(std::get<1>(md.field().fields), a, key + ".perturbation");
}

// Into `md`, a dynamics of the same grains and law (a copy of the primary).
template <contact_law Law>
void restore_dynamics(sheared_dynamics<Law>& md, const archive& a, const std::string& key) {
  restore_kinematics(md.state(), a, key);
  const auto n = md.state().n();
  const auto& scalars = a.matrix(key + ".scalars", 1, 6);
  md.box() = lees_edwards_box(scalars(0, 0), scalars(0, 1), scalars(0, 2));
  const auto step = a.get_integers(key + ".step");
  if (step.size() != 1 || step[0] < 0) throw std::invalid_argument("archive: '" + key + ".step' is not one step >= 0");
  md.set_clock(static_cast<std::uint64_t>(step[0]), scalars(0, 3));
  md.set_parameter("dt", scalars(0, 4));
  neighbor_list::saved_state nl;
  nl.skin = scalars(0, 5);
  for (const auto v : a.get_integers(key + ".list.row_start")) nl.row_start.push_back(static_cast<std::int32_t>(v));
  for (const auto v : a.get_integers(key + ".list.neighbors")) nl.neighbors.push_back(static_cast<std::int32_t>(v));
  if (!nl.row_start.empty() &&
      (nl.row_start.size() != static_cast<std::size_t>(n) + 1 || nl.row_start.back() != static_cast<std::int32_t>(nl.neighbors.size())))
    throw std::invalid_argument("archive: '" + key + ".list' row starts do not match " + std::to_string(n) +
                                " grains and " + std::to_string(nl.neighbors.size()) + " pairs");
  for (const auto j : nl.neighbors)
    if (j < 0 || j >= n) throw std::invalid_argument("archive: '" + key + ".list.neighbors' holds grain " + std::to_string(j));
  nl.positions_at_build = a.matrix(key + ".list.positions_at_build", 3, nl.row_start.empty() ? -1 : n);
  const auto& build = a.matrix(key + ".list.build", 1, 3);
  nl.strain_at_build = build(0, 0);
  nl.length_at_build = build(0, 1);
  nl.reach_at_build = build(0, 2);
  const auto builds = a.get_integers(key + ".list.builds");
  nl.builds = builds.size() == 1 ? static_cast<std::uint64_t>(builds[0]) : 0;
  neighbor_list list(nl.skin);
  list.restore(std::move(nl));
  const auto pairs = list.pair_count();
  contacts_of(md).restore(std::move(list), histories_from<Law>(a.matrix(key + ".history"), pairs, key + ".history"));
  md.restore_totals(totals_from(a.matrix(key + ".totals"), key + ".totals"));
  restore_perturbation(perturbation_of(md), a, key + ".perturbation");
}

// The parameters a restart must repeat, as exact text (doubles in shortest round-trip form), in
// strings "param.<name>"; and the protocol's name in "protocol".
struct restart_parameter {
  std::string name;    // the parameter's field name
  std::string option;  // the command-line option that sets it, for the message
  io::parameter_value value;
};
using restart_parameters = std::vector<restart_parameter>;
void store_parameters(io::checkpoint& c, const std::string& protocol, const restart_parameters& p);
// Throws std::invalid_argument naming the protocol, or the first parameter that differs, with
// both values and the option that sets it.
void check_parameters(const io::checkpoint& c, const std::string& file, const std::string& protocol,
                      const restart_parameters& p);
// The contact law's fields, for the list above.
void add_contact_parameters(restart_parameters& p, const contact_parameters& c);

// What every restart carries over from its checkpoint: the original run's metadata with the
// restart counted and its command line recorded, the number of frames the output had, and the
// file those frames are read from (this run's output, or the original's if it was moved).
struct restart_output {
  io::run_metadata meta;
  int frames = 0;
  std::string source;
};
restart_output restart_output_of(const io::checkpoint& c, const archive& a, const std::string& file,
                                 const std::string& output, const std::string& command_line);

// <output> with ".h5" replaced by ".ckpt.h5" (or ".ckpt.h5" appended).
std::string default_checkpoint_path(const std::string& output);

}  // namespace edwards
