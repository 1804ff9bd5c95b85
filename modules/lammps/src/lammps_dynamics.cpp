#include "edwards/lammps/lammps_dynamics.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <tuple>

#include <fmt/core.h>
#include <library.h>

#include "edwards/contact/granular_law.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/forces/perturbation_force.hpp"
#include "edwards/io/lammps_data.hpp"
#include "lammps_springs.hpp"

namespace edwards {

namespace {

// Far beyond any run: fix deform measures elapsed time from `start`, and a run given the same
// start and stop every time continues the previous one exactly (docs/lammps.md).
constexpr std::uint64_t stop_step = 1000000000000000ULL;

[[noreturn]] void fail(const std::string& field, double value, const std::string& accepted) {
  throw std::invalid_argument(fmt::format("lammps backend: {} = {:g} (accepted: {})", field, value, accepted));
}

// The elastic-only law on the gathered positions: its energy is the Hertz energy of every
// overlap, and its contact numbers are the contacts (LAMMPS' granular style computes neither).
using hertz_only = granular_law<hertz_normal, no_damping, frictionless>;

}  // namespace

namespace lammps_detail {

struct engine {
  void* lmp = nullptr;
  std::filesystem::path dir;  // scratch: the data file, the log
  // Read by the fix external callback (LAMMPS calls it every step on every rank).
  // The native engine's perturbation object (its checks, axes and signs; signs by LAMMPS id - 1,
  // the state's order): one force per axis, each axis with its own signs.
  perturbation_force perturbation;
  std::int64_t offset = 0;   // toolkit step - LAMMPS timestep
  // Run bookkeeping.
  std::uint64_t lammps_step = 0;   // LAMMPS' timestep
  std::uint64_t deform_start = 0;  // the `start` of every run since fix deform was (re)defined
  std::uint64_t pending = 0;       // steps asked for and not yet run
  std::uint64_t runs = 0;          // `run` commands issued
  bool needs_setup = true;         // the next run does LAMMPS' setup (pre yes)
  bool shearing = false;           // fix deform defined
  pair_force_field<hertz_only> contacts;

  explicit engine(double skin) : contacts(hertz_only{hertz_normal::from_material(1.0, 0.2), {}, {}}, skin) {}
  ~engine() {
    if (lmp) lammps_close(lmp);
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }
  engine(const engine&) = delete;
  engine& operator=(const engine&) = delete;

  void command(const std::string& line) const { lammps_command(lmp, line.c_str()); }
};

// fix external, pf/callback: the perturbing force on this rank's atoms, by id. Zeroed when off,
// because fix external keeps the array between calls.
void perturbation_callback(void* ptr, std::int64_t timestep, int nlocal, int* ids, double** /*x*/, double** f) {
  const auto& e = *static_cast<const engine*>(ptr);
  const auto& p = e.perturbation;
  const std::int64_t step = timestep + e.offset;
  const bool on = step >= 0 && p.active(static_cast<std::uint64_t>(step));
  for (int i = 0; i < nlocal; ++i) {
    f[i][0] = f[i][1] = f[i][2] = 0.0;
    if (on) p.add_force(static_cast<std::size_t>(ids[i] - 1), f[i]);
  }
}

}  // namespace lammps_detail

void lammps_options::validate() const {
  contact.validate();
  if (contact.damping != "none" && contact.damping != "viscoelastic")
    throw std::invalid_argument("lammps backend: contact.damping = '" + contact.damping +
                                "' (accepted: none, viscoelastic: the dampings pair_style granular shares with edwards)");
  if (!(dt > 0.0 && std::isfinite(dt))) fail("dt", dt, "> 0, finite");
  if (!(skin >= 0.0 && std::isfinite(skin))) fail("skin", skin, ">= 0, finite (0: 0.1 x the largest radius)");
  if (log.empty()) throw std::invalid_argument("lammps backend: log = '' (accepted: a path, or none)");
}

std::vector<std::string> lammps_pair_commands(const contact_parameters& c) {
  lammps_options o;
  o.contact = c;
  o.dt = 1.0;
  o.validate();
  // hertz/material takes Young's modulus: E = 2 G (1 + nu) gives K_n = 4 G / (3 (1 - nu)), and
  // mindlin NULL derives K_t = 4 G / (2 - nu) from it (docs/lammps.md, Parameters).
  const double young = 2.0 * c.shear_modulus * (1.0 + c.poisson_ratio);
  const bool damped = c.damping == "viscoelastic";
  return {"pair_style granular",
          fmt::format("pair_coeff * * hertz/material {:.17g} {:.17g} {:.17g} tangential mindlin NULL {:.17g} {:.17g} "
                      "damping viscoelastic",
                      young, damped ? c.eta_n : 0.0, c.poisson_ratio, damped ? c.tangential_ratio : 0.0, c.friction)};
}

lammps_dynamics::lammps_dynamics(const particle_state& s, const lees_edwards_box& box, const lammps_options& options)
    : options_(options), box_(box), state_(s) {
  options_.validate();
  if (s.size() == 0) throw std::invalid_argument("lammps backend: the packing has 0 grains (accepted: >= 1)");
  if (!(box.length() > 0.0 && std::isfinite(box.length()))) fail("box.length", box.length(), "> 0, finite");
  if (!std::isfinite(box.shear_rate())) fail("box.shear_rate", box.shear_rate(), "finite");
  if (options_.skin == 0.0) options_.skin = 0.1 * s.max_radius();
  start(s, box_);
}

void lammps_dynamics::start(const particle_state& s, const lees_edwards_box& cell) {
  engine_ = std::make_unique<lammps_detail::engine>(options_.skin);
  auto& e = *engine_;

  // Every rank writes its own copy of the data file (LAMMPS reads it on rank 0 only, and a rank
  // does not know its number before LAMMPS starts), so no rank waits for another's file.
  std::string tmpl = (std::filesystem::temp_directory_path() / "edwards_lammps_XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("lammps backend: cannot create a scratch directory in " + tmpl);
  e.dir = tmpl;
  particle_state numbered = s;  // LAMMPS ids 1..N: gather_atoms returns atoms in id order
  for (std::size_t i = 0; i < numbered.size(); ++i) numbered.id[i] = static_cast<std::int64_t>(i) + 1;
  const auto data = (e.dir / "start.data").string();
  io::write_lammps_data(data, numbered, cell, "edwards lammps backend start");

  const std::string log = options_.log == "none" ? (e.dir / "log.lammps").string() : options_.log;
  std::vector<std::string> args{"edwards", "-nocite", "-log", log};
  if (!options_.screen) args.insert(args.end(), {"-screen", "none"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  // Without an MPI communicator LAMMPS uses MPI_COMM_WORLD (initialising MPI itself): one rank
  // alone, or LAMMPS' domain decomposition over all ranks of mpirun. MPI is finalised at exit,
  // once, since it cannot be initialised twice in one process.
  static const bool finalize_registered = [] { return std::atexit(lammps_mpi_finalize) == 0; }();
  (void)finalize_registered;
  e.lmp = lammps_open_no_mpi(static_cast<int>(argv.size()), argv.data(), nullptr);
  if (!e.lmp) throw std::runtime_error("lammps backend: lammps_open_no_mpi failed");

  e.command("units lj");
  e.command("atom_style sphere");
  e.command("atom_modify map array");
  e.command("boundary p p p");
  e.command("comm_modify vel yes");  // ghost velocities: the damping and Mindlin forces need them
  // Frictional: newton on, so that LAMMPS keeps one tangential spring per contact, as edwards
  // does. With newton off a pair through a periodic boundary (or between two ranks) is computed
  // from both sides, each with its own spring; the two drift apart by round-off (or more, when
  // one side sees the contact open for a step and resets its spring), and a new neighbour list
  // that makes such a pair an interior one (a fork's, or the instance's own next one) keeps
  // only one of them. Frictionless, the springs never act: newton off, as before.
  e.command(options_.contact.friction != 0.0 ? "newton on" : "newton off");
  e.command("read_data " + data);
  if (lammps_get_natoms(e.lmp) != static_cast<double>(s.size()))
    throw std::runtime_error(fmt::format("lammps backend: LAMMPS read {} atoms of {} (log: {})",
                                         lammps_get_natoms(e.lmp), s.size(), log));
  for (const auto& line : lammps_pair_commands(options_.contact)) e.command(line);
  e.command(fmt::format("neighbor {:.17g} bin", options_.skin));
  e.command(fmt::format("neigh_modify every 1 delay 0 check {}", options_.reneighbor_every_step ? "no" : "yes"));
  e.command(fmt::format("timestep {:.17g}", options_.dt));
  e.command("fix integrate all nve/sphere");
  if (cell.shear_rate() != 0.0) {
    e.command(fmt::format("fix shear all deform 1 yz erate {:.17g} remap v flip yes", cell.shear_rate()));
    e.shearing = true;
  }
  e.command("fix perturb all external pf/callback 1 1");
  lammps_set_fix_external_callback(e.lmp, "perturb", &lammps_detail::perturbation_callback, &e);
  // fix external adds its caller-set virial to compute pressure's; LAMMPS leaves it uninitialised
  // until set (a NaN in one component was seen), and the perturbing force has none of its own.
  double no_virial[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  lammps_fix_external_set_virial_global(e.lmp, "perturb", no_virial);
  lammps_fix_external_set_energy_global(e.lmp, "perturb", 0.0);
  // The virial of LAMMPS' own forces, for the pressure observable; on the thermo line so that it
  // is tallied on the last step of every run (thermo 0: first and last step only).
  e.command("compute edwards_virial all pressure NULL virial");
  e.command("thermo_style custom step c_edwards_virial[1]");
  e.command("thermo 0");
  e.command("thermo_modify norm no");
  // LAMMPS' setup evaluates the forces of the start, as dem_dynamics' constructor does.
  flush();
}

lammps_fork_data lammps_dynamics::fork_data() const {
  lammps_fork_data d;
  d.state = state();  // runs the pending steps
  d.box = box_;
  d.step = step_;
  d.time = time_;
  d.totals = totals();
  d.contact_numbers = contact_numbers();
  // The springs as LAMMPS holds them after its last run (state() ran the pending steps).
  // Frictionless, they never act (the Coulomb cap is zero): not carried.
  if (options_.contact.friction != 0.0) {
    auto r = lammps_detail::gather_springs(engine_->lmp, d.state.size());
    d.spring_values = r.values;
    d.springs = std::move(r.by_atom);
  }
  return d;
}

lammps_dynamics lammps_dynamics::from_fork_data(const lammps_fork_data& data, const lammps_options& options) {
  return lammps_dynamics(data, options, fork_tag{});
}

lammps_dynamics lammps_dynamics::fork() const { return from_fork_data(fork_data(), options_); }

lammps_dynamics::lammps_dynamics(const lammps_fork_data& data, const lammps_options& options, fork_tag)
    : options_(options), box_(data.box), state_(data.state), forked_(true) {
  options_.validate();
  const auto n = data.state.size();
  if (n == 0) throw std::invalid_argument("lammps backend: fork data of 0 grains (accepted: >= 1)");
  if (!(data.box.length() > 0.0 && std::isfinite(data.box.length()))) fail("fork data box.length", data.box.length(), "> 0, finite");
  if (data.contact_numbers.size() != n)
    throw std::invalid_argument(fmt::format("lammps backend: fork data contact_numbers has {} entries for {} grains "
                                            "(accepted: one per grain)", data.contact_numbers.size(), n));
  const bool springs = options_.contact.friction != 0.0;
  if (springs ? data.springs.size() != n : !data.springs.empty())
    throw std::invalid_argument(fmt::format(
        "lammps backend: fork data springs has {} records for {} grains at mu = {:g} (accepted: one per grain with "
        "friction, none without)", data.springs.size(), n, options_.contact.friction));
  if (options_.skin == 0.0) options_.skin = 0.1 * data.state.max_radius();
  lees_edwards_box cell = box_;
  cell.advance(options_.dt);  // one step ahead: fix deform sets the tilt at the end of a step
  start(state_, cell);
  tilt_lead_ = box_.shear_rate() * options_.dt * box_.length();
  set_clock(data.step, data.time);
  auto& e = *engine_;
  // After the setup (which would have cleared or rescaled them) and before the first step.
  if (springs) lammps_detail::scatter_springs(e.lmp, {data.spring_values, data.springs});
  // The given forces of this step replace those of the setup (run ... pre no: no setup before
  // the next step, so the first half-kick uses them).
  coords f = state_.f, torque = state_.torque;
  lammps_scatter_atoms(e.lmp, const_cast<char*>("f"), 1, 3, f.data());
  lammps_scatter_atoms(e.lmp, const_cast<char*>("torque"), 1, 3, torque.data());
  // The state and the totals are the given step's (LAMMPS' setup virial is not: it saw the cell
  // one step ahead).
  gathered_step_ = measured_step_ = step_;
  totals_ = data.totals;
  contact_numbers_ = data.contact_numbers;
}

std::vector<lammps_dynamics::tangential_spring> lammps_dynamics::tangential_springs() const {
  flush();
  const auto r = lammps_detail::gather_springs(engine_->lmp, state_.size());
  std::vector<tangential_spring> out;
  const auto width = static_cast<std::size_t>(r.values) + 1;  // partner id, then the values
  for (std::size_t i = 0; i < r.by_atom.size(); ++i) {
    const auto& rec = r.by_atom[i];
    if (rec.empty()) continue;
    const auto partners = static_cast<std::size_t>(rec[0]);
    if (partners > 0 && r.values < 3)
      throw std::runtime_error(fmt::format(
          "lammps backend: {} history values per contact (accepted: >= 3, the Mindlin displacement first)",
          r.values));
    for (std::size_t k = 0; k < partners; ++k) {
      const double* p = rec.data() + 1 + k * width;
      tangential_spring s;
      s.i = i;
      s.j = static_cast<std::size_t>(p[0]) - 1;
      s.xi = vec3(p[1], p[2], p[3]);
      out.push_back(s);
    }
  }
  std::sort(out.begin(), out.end(), [](const tangential_spring& a, const tangential_spring& b) {
    return std::tie(a.i, a.j) < std::tie(b.i, b.j);
  });
  return out;
}

lammps_dynamics::~lammps_dynamics() = default;
lammps_dynamics::lammps_dynamics(lammps_dynamics&&) noexcept = default;
lammps_dynamics& lammps_dynamics::operator=(lammps_dynamics&&) noexcept = default;

void lammps_dynamics::advance(std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) box_.advance(options_.dt);  // as dem_dynamics, step by step
  step_ += steps;
  time_ += static_cast<double>(steps) * options_.dt;
  engine_->pending += steps;
}

void lammps_dynamics::flush() const {
  auto& e = *engine_;
  if (e.pending == 0 && !e.needs_setup) return;
  // pre no: no setup between runs, so a run continues the previous one as if it were one run.
  e.command(fmt::format("run {} start {} stop {} pre {} post no", e.pending, e.deform_start, stop_step,
                        e.needs_setup ? "yes" : "no"));
  e.lammps_step += e.pending;
  ++e.runs;
  e.pending = 0;
  e.needs_setup = false;
}

void lammps_dynamics::gather() const {
  flush();
  if (gathered_step_ == step_) return;
  auto& e = *engine_;
  const auto n = state_.n();
  std::vector<int> image(static_cast<std::size_t>(3 * n));
  lammps_gather_atoms(e.lmp, const_cast<char*>("x"), 1, 3, state_.x.data());
  lammps_gather_atoms(e.lmp, const_cast<char*>("v"), 1, 3, state_.v.data());
  lammps_gather_atoms(e.lmp, const_cast<char*>("omega"), 1, 3, state_.w.data());
  lammps_gather_atoms(e.lmp, const_cast<char*>("f"), 1, 3, state_.f.data());
  lammps_gather_atoms(e.lmp, const_cast<char*>("torque"), 1, 3, state_.torque.data());
  lammps_gather_atoms(e.lmp, const_cast<char*>("image"), 0, 3, image.data());
  double lo[3], hi[3], xy = 0.0, yz = 0.0, xz = 0.0;
  int periodic[3], change = 0;
  lammps_extract_box(e.lmp, lo, hi, &xy, &yz, &xz, periodic, &change);
  const double length = box_.length();
  const double jump = box_.velocity_jump();
  yz -= tilt_lead_;  // a fork's cell leads the positions' box by one step
  // LAMMPS' cell is tilted by yz and grains may stand outside it between reneighbourings; the
  // cube's z images are displaced by the same lattice vector (0, yz, L), so a z crossing moves y
  // by -+yz and v_y by -+ rate L, and y is then folded by whole periods (the same lattice point).
  for (Eigen::Index i = 0; i < n; ++i) {
    auto x = state_.x.col(i);
    int* im = image.data() + 3 * i;
    for (int k = 0; k < 3; ++k) x[k] -= lo[k];
    while (x[2] >= length) {
      x[2] -= length;
      x[1] -= yz;
      state_.v(1, i) -= jump;
      ++im[2];
    }
    while (x[2] < 0.0) {
      x[2] += length;
      x[1] += yz;
      state_.v(1, i) += jump;
      --im[2];
    }
    for (int k = 0; k < 2; ++k) {
      const double shift = std::floor(x[k] / length);
      x[k] -= shift * length;
      im[k] += static_cast<int>(shift);
      if (x[k] >= length) {
        x[k] -= length;
        ++im[k];
      }
    }
    for (int k = 0; k < 3; ++k) state_.image(k, i) = im[k];
  }
  gathered_step_ = step_;
  ++gathers_;
}

const particle_state& lammps_dynamics::state() const {
  gather();
  return state_;
}

void lammps_dynamics::measure() const {
  gather();
  if (measured_step_ == step_) return;
  auto& e = *engine_;
  particle_state scratch = state_;
  scratch.f.setZero();
  scratch.torque.setZero();
  totals_ = e.contacts.accumulate(scratch, box_, 0.0, step_);
  contact_numbers_ = e.contacts.contact_numbers();
  // LAMMPS' virial W = P V (units lj: nktv2p = 1); components xx, yy, zz, xy, xz, yz.
  const auto* p = static_cast<const double*>(lammps_extract_compute(e.lmp, "edwards_virial", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR));
  if (!p) throw std::runtime_error("lammps backend: compute edwards_virial gave no vector");
  const double v = box_.volume();
  totals_.virial << p[0], p[3], p[4], p[3], p[1], p[5], p[4], p[5], p[2];
  totals_.virial *= v;
  measured_step_ = step_;
}

const force_totals& lammps_dynamics::totals() const {
  measure();
  return totals_;
}

const std::vector<int>& lammps_dynamics::contact_numbers() const {
  measure();
  return contact_numbers_;
}

void lammps_dynamics::set_parameter(std::string_view name, double value) {
  auto& e = *engine_;
  if (forked())
    throw std::invalid_argument("lammps backend: set_parameter('" + std::string(name) +
                                "') on a fork (accepted: on a backend made by the constructor; a fork's cell leads "
                                "its box by the step of the rate and dt it started with)");
  if (name == "shear_rate") {
    if (!std::isfinite(value)) fail("shear_rate", value, "finite");
    flush();
    if (e.shearing) e.command("unfix shear");
    e.shearing = value != 0.0;
    // A new fix deform measures time from now: its start is this step.
    if (e.shearing) e.command(fmt::format("fix shear all deform 1 yz erate {:.17g} remap v flip yes", value));
    e.deform_start = e.lammps_step;
    e.needs_setup = true;
    box_.set_shear_rate(value);
  } else if (name == "dt") {
    if (!(value > 0.0 && std::isfinite(value))) fail("dt", value, "> 0, finite");
    flush();
    e.command(fmt::format("timestep {:.17g}", value));
    e.needs_setup = true;  // nve/sphere reads the time step in its init
    options_.dt = value;
  } else {
    throw std::invalid_argument("lammps backend: unknown parameter '" + std::string(name) +
                                "' (accepted: shear_rate, dt)");
  }
}

double lammps_dynamics::parameter(std::string_view name) const {
  if (name == "shear_rate") return box_.shear_rate();
  if (name == "dt") return options_.dt;
  throw std::invalid_argument("lammps backend: unknown parameter '" + std::string(name) + "'");
}

void lammps_dynamics::set_perturbation(double amplitude, int axis, std::vector<double> eps, std::uint64_t start_step) {
  std::vector<perturbed_axis> one;
  one.push_back({axis, std::move(eps)});
  set_perturbation(amplitude, std::move(one), start_step);
}

void lammps_dynamics::set_perturbation(double amplitude, std::vector<perturbed_axis> axes, std::uint64_t start_step) {
  for (const auto& a : axes)
    if (a.eps.size() != state_.size())
      throw std::invalid_argument(fmt::format("lammps backend: {} perturbation signs for {} grains (accepted: one per grain)",
                                              a.eps.size(), state_.size()));
  perturbation_force next;
  next.set(amplitude, std::move(axes), start_step);  // the native checks: finite, each axis once, zero net force
  flush();  // the steps asked for so far run under the old force
  auto& e = *engine_;
  e.perturbation = std::move(next);
  // A force switched on at the current step must act in its second half-kick as well, as
  // perturbation_force::accumulate adds it to the forces of the step just reached in the fdt
  // branches: add it to LAMMPS' current forces (the callback runs only in later steps).
  if (start_step <= step_) {
    const auto n = state_.n();
    coords f(3, n);
    lammps_gather_atoms(e.lmp, const_cast<char*>("f"), 1, 3, f.data());
    for (Eigen::Index i = 0; i < n; ++i) e.perturbation.add_force(static_cast<std::size_t>(i), f.col(i).data());
    lammps_scatter_atoms(e.lmp, const_cast<char*>("f"), 1, 3, f.data());
    gathered_step_ = measured_step_ = ~std::uint64_t{0};
  }
}

void lammps_dynamics::clear_perturbation() {
  flush();
  engine_->perturbation.clear();
}

void lammps_dynamics::set_clock(std::uint64_t step, double time) {
  flush();
  engine_->offset = static_cast<std::int64_t>(step) - static_cast<std::int64_t>(engine_->lammps_step);
  step_ = step;
  time_ = time;
  gathered_step_ = measured_step_ = ~std::uint64_t{0};
}

std::uint64_t lammps_dynamics::run_count() const { return engine_->runs; }

int lammps_dynamics::rank() const { return lammps_extract_setting(engine_->lmp, "world_rank"); }
int lammps_dynamics::ranks() const { return lammps_extract_setting(engine_->lmp, "world_size"); }

void lammps_dynamics::command(const std::string& line) {
  flush();
  engine_->command(line);
  gathered_step_ = measured_step_ = ~std::uint64_t{0};
}

}  // namespace edwards
