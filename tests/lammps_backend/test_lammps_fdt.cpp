// `edwards fdt --backend lammps` against the native engine: lammps_dynamics::fork (what a branch
// is), then run_fdt itself through the LAMMPS engine (fdt_lammps_engine.hpp, the factory the
// program uses) and natively on the same packing: the same MSD and response series at short lags
// (the dynamics agree to round-off before chaos amplifies it) and the same T_dyn within the
// combined error. A backend that applied the wrong force amplitude fails the same comparison.
// With friction a fork must carry its parent's tangential springs (exactly: they are compared)
// and continue it to round-off; run_fdt's frictional series then agree with the native ones to
// the size of the engines' frictional conventions (docs/lammps.md).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include <unistd.h>

#include "backend_support.hpp"
#include "edwards/lammps/lammps_dynamics.hpp"
#include "edwards/protocols/fdt.hpp"
#include "fdt_lammps_engine.hpp"
#include "reliability/reliability_support.hpp"
#ifdef EDWARDS_TEST_MPI
#include <mpi.h>
#endif

using namespace edwards;
using namespace edwards::backend_test;

namespace {

constexpr double rate = 1e-3;

lammps_options options_for(double mu, bool damped) {
  lammps_options o;
  o.contact = law(mu, damped);
  o.dt = dt;
  o.skin = 0.2;
  return o;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("edwards_test_lammps_fdt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// The experiment of the comparison: frictionless, viscoelastic, rate 1e-3 on the oracle's packing
// sheared to 0.3; windows of strain 0.05 (2500 steps), 10 lags, twin runs, one force.
fdt_parameters small_run(const std::string& output) {
  fdt_parameters p;
  p.contact = law(0.0, true);
  p.shear_rate = rate;
  p.dt = dt;
  p.transient_strain = 0.02;
  p.origins = 8;
  p.window_strain = 0.05;
  p.lags = 10;
  p.forces = {2e-4};
  p.twin = true;
  p.output = scratch(output).string();
  p.control.progress_seconds = 0.0;
  p.control.checkpoint_seconds = 0.0;
  return p;
}

// A backend that gets the force amplitude wrong by a factor: what the comparison must catch.
class scaled_force_engine final : public fdt_engine {
 public:
  scaled_force_engine(std::unique_ptr<fdt_engine> e, double factor) : e_(std::move(e)), factor_(factor) {}
  void advance(std::uint64_t steps) override { e_->advance(steps); }
  [[nodiscard]] const particle_state& state() const override { return e_->state(); }
  [[nodiscard]] const lees_edwards_box& box() const override { return e_->box(); }
  [[nodiscard]] double time() const override { return e_->time(); }
  [[nodiscard]] std::uint64_t step_count() const override { return e_->step_count(); }
  [[nodiscard]] double dt() const override { return e_->dt(); }
  [[nodiscard]] const force_totals& totals() const override { return e_->totals(); }
  [[nodiscard]] const std::vector<int>& contact_numbers() const override { return e_->contact_numbers(); }
  [[nodiscard]] std::unique_ptr<fdt_engine> fork() const override {
    return std::make_unique<scaled_force_engine>(e_->fork(), factor_);
  }
  void perturb(double f, std::vector<perturbed_axis> axes) override { e_->perturb(factor_ * f, std::move(axes)); }
  [[nodiscard]] int rank() const override { return e_->rank(); }
  [[nodiscard]] int ranks() const override { return e_->ranks(); }

 private:
  std::unique_ptr<fdt_engine> e_;
  double factor_;
};

// How closely two runs agree: the largest relative difference of the mean MSD and of the mean
// response over the first `lags` lags with t > 0 (all species), and whether every species' T_dyn
// agrees within two combined errors.
struct agreement {
  double msd = 0.0, chi = 0.0;
  bool temperatures = true;
};
agreement compare(const fdt_summary& a, const fdt_summary& b, std::size_t lags) {
  agreement g;
  REQUIRE(a.per_force.size() == b.per_force.size());
  for (std::size_t j = 0; j < a.per_force.size(); ++j) {
    const auto& x = a.per_force[j].fdt;
    const auto& y = b.per_force[j].fdt;
    REQUIRE(x.components.size() == y.components.size());
    REQUIRE(x.lag == y.lag);
    for (std::size_t c = 0; c < x.components.size(); ++c) {
      const auto& p = x.components[c];
      const auto& q = y.components[c];
      for (std::size_t k = 1; k <= lags && k < p.msd_mean.size(); ++k) {
        g.msd = std::max(g.msd, std::abs(p.msd_mean[k] - q.msd_mean[k]) / std::abs(p.msd_mean[k]));
        g.chi = std::max(g.chi, std::abs(p.chi_mean[k] - q.chi_mean[k]) / std::abs(p.chi_mean[k]));
      }
      const auto& s = p.temperature;
      const auto& t = q.temperature;
      MESSAGE(fmt::format("{}: T_dyn native {:.5g} +- {:.2g}, other {:.5g} +- {:.2g}", p.name, s.value, s.error, t.value,
                          t.error));
      if (!(std::abs(s.value - t.value) <= 2.0 * std::hypot(s.error, t.error))) g.temperatures = false;
    }
  }
  return g;
}

}  // namespace

TEST_CASE("a fork continues its parent: no setup force, tilt lag removed, two forks identical") {
  const auto start = sheared_start(0.3, rate);
  const long steps = 1000;
  // Natively, without the strain shift the plain backend needs (docs/lammps.md, tilt lag).
  particle_state native;
  lees_edwards_box native_box;
  with_contact_law(law(0.0, true), [&](auto l) {
    using field_t = pair_force_field<decltype(l)>;
    dem_dynamics<field_t> md(start.state, start.box, field_t(l, 0.2), dt);
    for (long k = 0; k < steps; ++k) md.step();
    native = md.state();
    native_box = md.box();
    return 0;
  });
  const lammps_dynamics plain(start.state, start.box, options_for(0.0, true));
  auto a = plain.fork();
  auto b = plain.fork();
  CHECK(a.forked());
  CHECK(!plain.forked());
  CHECK(a.step_count() == plain.step_count());
  CHECK((a.state().f.array() == plain.state().f.array()).all());  // the parent's forces, not a new setup's
  a.advance(static_cast<std::uint64_t>(steps));
  b.advance(static_cast<std::uint64_t>(steps / 2));
  (void)b.state();
  b.advance(static_cast<std::uint64_t>(steps / 2));
  const auto g = gap(native, a.state(), native_box);
  MESSAGE(fmt::format("fork vs native after {} viscoelastic steps at rate {}: max |dx| = {:.2e}, max |dv| = {:.2e}",
                      steps, rate, g.x, g.v));
  CHECK(g.x < 1e-9);
  CHECK(g.v < 1e-9 * native_box.velocity_jump());
  CHECK(a.box().strain() == doctest::Approx(native_box.strain()).epsilon(1e-12));
  CHECK((a.state().x.array() == b.state().x.array()).all());
  CHECK((a.state().v.array() == b.state().v.array()).all());
  // A fork of a fork, mid-run, continues it to round-off (a new instance orders its pairs anew).
  auto c = a.fork();
  a.advance(200);
  c.advance(200);
  const auto h = gap(a.state(), c.state(), a.box());
  MESSAGE(fmt::format("fork of a fork after 200 more steps: max |dx| = {:.2e}", h.x));
  CHECK(h.x < 1e-11);
  CHECK_THROWS_WITH_AS(a.set_parameter("shear_rate", 2e-3), doctest::Contains("on a fork"), std::invalid_argument);
}

TEST_CASE("a frictional fork carries the springs: it continues its parent to round-off, two forks are identical") {
  const double mu = 0.3;
  const auto start = sheared_start(0.3, rate);
  const lammps_dynamics plain(start.state, start.box, options_for(mu, true));
  // As the fdt engine starts (fdt_lammps_engine.hpp): a fork, without the tilt lag, then sheared
  // to strain 0.03 so that the springs are loaded and many contacts slide.
  auto parent = plain.fork();
  parent.advance(1500);
  const auto springs = parent.tangential_springs();
  const auto& s = parent.state();
  const contact_parameters c = law(mu, true);
  std::size_t loaded = 0, at_cap = 0;
  double most = 0.0;
  for (const auto& sp : springs) {
    const vec3 r = parent.box().minimum_image(
        vec3(s.x.col(static_cast<Eigen::Index>(sp.i)) - s.x.col(static_cast<Eigen::Index>(sp.j))));
    const double ri = s.radius[sp.i], rj = s.radius[sp.j];
    const double delta = ri + rj - r.norm();
    if (delta <= 0.0 || sp.xi.norm() == 0.0) continue;
    ++loaded;
    // The spring's force against the Coulomb bound of the elastic normal force (damping moves
    // the bound a little either way): near 1 for a sliding contact.
    const double a = std::sqrt(ri * rj / (ri + rj) * delta);
    const double ratio = c.k_t() * a * sp.xi.norm() / (mu * c.k_n() * a * delta);
    most = std::max(most, ratio);
    if (ratio > 0.95) ++at_cap;
  }
  MESSAGE(fmt::format("parent after 1500 frictional steps: {} spring entries (both sides of each contact), {} loaded "
                      "in overlapping pairs, {} within 5 % of the Coulomb bound or beyond (largest ratio {:.3f})",
                      springs.size(), loaded, at_cap, most));
  CHECK(loaded > 100);
  CHECK(at_cap > 10);
  // One spring per contact (newton on): each entry is its partner's exact opposite.
  std::map<std::pair<std::size_t, std::size_t>, vec3> by_pair;
  for (const auto& sp : springs) by_pair[{sp.i, sp.j}] = sp.xi;
  std::size_t unmatched = 0;
  for (const auto& [k, xi] : by_pair) {
    const auto it = by_pair.find({k.second, k.first});
    if (it == by_pair.end() || xi != -it->second) ++unmatched;
  }
  CHECK(unmatched == 0);

  auto a = parent.fork();
  auto b = parent.fork();
  // What a fork was given is the parent's, exactly; and what LAMMPS made of it: after a run of no
  // steps (LAMMPS copies the neighbour list's histories back at its end), still the parent's.
  const auto same = [](const std::vector<lammps_dynamics::tangential_spring>& x,
                       const std::vector<lammps_dynamics::tangential_spring>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k].i != y[k].i || x[k].j != y[k].j || x[k].xi != y[k].xi) return false;
    return true;
  };
  CHECK(same(a.tangential_springs(), springs));
  auto listed = parent.fork();
  listed.command("run 0 pre no post no");
  CHECK(same(listed.tangential_springs(), springs));
  CHECK((a.state().f.array() == parent.state().f.array()).all());
  CHECK((a.state().torque.array() == parent.state().torque.array()).all());

  const std::uint64_t more = 500;
  parent.advance(more);
  a.advance(more);
  b.advance(more / 2);
  (void)b.state();
  b.advance(more / 2);
  const auto g = gap(parent.state(), a.state(), parent.box());
  const double dw = (parent.state().w - a.state().w).cwiseAbs().maxCoeff();
  MESSAGE(fmt::format("fork vs its parent {} frictional steps after the fork: max |dx| = {:.2e}, max |dv| = {:.2e}, "
                      "max |dw| = {:.2e}",
                      more, g.x, g.v, dw));
  CHECK(g.x < 1e-10);
  CHECK(g.v < 1e-10 * parent.box().velocity_jump());
  CHECK(dw < 1e-10 * parent.box().velocity_jump() / s.radius.minCoeff());
  // The twin requirement: two forks of one instance are the same run to the bit.
  CHECK((a.state().x.array() == b.state().x.array()).all());
  CHECK((a.state().v.array() == b.state().v.array()).all());
  CHECK((a.state().w.array() == b.state().w.array()).all());
  CHECK(same(a.tangential_springs(), b.tangential_springs()));
}

TEST_CASE("run_fdt through the LAMMPS backend gives the native MSD and response, and T_dyn within errors") {
  const auto start = sheared_start(0.3, 0.0);
  const auto native = run_fdt(start, small_run("native.h5"), {});
  const auto factory = cli::lammps_engine_factory(options_for(0.0, true));
  const auto lammps = run_fdt(start, small_run("lammps.h5"), {}, factory);
  // A backend that applies the wrong force (10 % too strong): the comparison must catch it.
  const fdt_engine_factory wrong{
      "lammps", [&](const particle_state& s, const lees_edwards_box& box, const contact_parameters& contact,
                    double step_dt, std::uint64_t step, double time) -> std::unique_ptr<fdt_engine> {
        return std::make_unique<scaled_force_engine>(factory.start(s, box, contact, step_dt, step, time), 1.1);
      },
      {}};
  const auto off = run_fdt(start, small_run("wrong.h5"), {}, wrong);
  REQUIRE(!native.interrupted);
  REQUIRE(!lammps.interrupted);
  CHECK(lammps.steps_total == native.steps_total);
  // Under mpirun (test_lammps_fdt_mpi2) LAMMPS' rank 0 alone holds the results; the others took
  // part in every step and return the counts only.
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (rank && std::atoi(rank) != 0) {
    CHECK(lammps.per_force.empty());
    return;
  }
  CHECK(lammps.species == native.species);
  const auto g = compare(native, lammps, 3);
  MESSAGE(fmt::format("first 3 lags: max relative difference of mean MSD {:.2e}, of mean response {:.2e}", g.msd, g.chi));
  CHECK(g.msd < 1e-6);
  CHECK(g.chi < 1e-6);
  CHECK(g.temperatures);
  const auto late = compare(native, lammps, 10);
  MESSAGE(fmt::format("all 10 lags: max relative difference of mean MSD {:.2e}, of mean response {:.2e}", late.msd,
                      late.chi));
  // The background observables of the unperturbed windows agree as well.
  REQUIRE(native.kinetic_temperature_x.size() == lammps.kinetic_temperature_x.size());
  for (std::size_t c = 0; c < native.kinetic_temperature_x.size(); ++c)
    CHECK(lammps.kinetic_temperature_x[c] == doctest::Approx(native.kinetic_temperature_x[c]).epsilon(1e-6));
  MESSAGE(fmt::format("pressure native {:.8g}, LAMMPS {:.8g}; T_kin,x of {} native {:.8g}, LAMMPS {:.8g}", native.pressure,
                      lammps.pressure, native.species.front(), native.kinetic_temperature_x.front(),
                      lammps.kinetic_temperature_x.front()));
  CHECK(lammps.pressure == doctest::Approx(native.pressure).epsilon(1e-6));
  CHECK(std::filesystem::exists(small_run("lammps.h5").output));
  const auto w = compare(native, off, 3);
  MESSAGE(fmt::format("force x 1.1: max relative difference of mean response {:.2e}", w.chi));
  CHECK(w.chi > 1e-2);
}

TEST_CASE("run_fdt through the LAMMPS backend with friction: the native series within the conventions' difference") {
  // mu = 0.3, viscoelastic: every origin's unperturbed window and branches are forks, which carry
  // the tangential springs. With friction the engines differ by documented conventions that the
  // run cannot bridge (docs/lammps.md): pair granular's torque arm R - delta/2 against edwards'
  // R, at every step, and the spring increment of the first force evaluation (edwards' adds
  // v_t dt, LAMMPS' setup none), at the start. The first lags' series agree to the size of those
  // (1.0e-2 and 2.1e-2 measured), not to round-off as without friction. The bounds leave a
  // factor 3 and 2; forks that dropped the springs give 1.03 for the MSD (and 4.8e-2 for the
  // response, which the fork test above catches exactly).
  const double mu = 0.3;
  const auto start = sheared_start(0.3, 0.0);
  auto p_native = small_run("native_mu.h5");
  auto p_lammps = small_run("lammps_mu.h5");
  p_native.contact = p_lammps.contact = law(mu, true);
  const auto native = run_fdt(start, p_native, {});
  const auto lammps = run_fdt(start, p_lammps, {}, cli::lammps_engine_factory(options_for(mu, true)));
  REQUIRE(!native.interrupted);
  REQUIRE(!lammps.interrupted);
  CHECK(lammps.steps_total == native.steps_total);
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (rank && std::atoi(rank) != 0) return;
  const auto g = compare(native, lammps, 3);
  MESSAGE(fmt::format("mu = {}, first 3 lags: max relative difference of mean MSD {:.2e}, of mean response {:.2e}", mu,
                      g.msd, g.chi));
  const auto late = compare(native, lammps, 10);
  MESSAGE(fmt::format("mu = {}, all 10 lags: max relative difference of mean MSD {:.2e}, of mean response {:.2e}", mu,
                      late.msd, late.chi));
  MESSAGE(fmt::format("mu = {}: pressure native {:.8g}, LAMMPS {:.8g}; T_kin,x of {} native {:.8g}, LAMMPS {:.8g}", mu,
                      native.pressure, lammps.pressure, native.species.front(), native.kinetic_temperature_x.front(),
                      lammps.kinetic_temperature_x.front()));
  CHECK(g.msd < 3e-2);
  CHECK(g.chi < 4e-2);
  CHECK(g.temperatures);
}

TEST_CASE("run_fdt through the LAMMPS backend along x and z at once gives the native series of both axes") {
  // fdt --axes xz: every branch feels f eps_i along x and f eps'_i along z (two sign patterns),
  // which the backend hands to LAMMPS' fix external as one force per axis.
  const auto start = sheared_start(0.3, 0.0);
  auto p_native = small_run("native_xz.h5");
  auto p_lammps = small_run("lammps_xz.h5");
  p_native.axes = p_lammps.axes = {0, 2};
  p_native.origins = p_lammps.origins = 4;
  const auto native = run_fdt(start, p_native, {});
  const auto lammps = run_fdt(start, p_lammps, {}, cli::lammps_engine_factory(options_for(0.0, true)));
  REQUIRE(!lammps.interrupted);
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (rank && std::atoi(rank) != 0) return;
  // Each species' two-axis mean and each axis alone, x and z: 6 components.
  REQUIRE(native.per_force.front().fdt.components.size() == 6);
  const auto g = compare(native, lammps, 3);
  MESSAGE(fmt::format("x and z, first 3 lags: max relative difference of mean MSD {:.2e}, of mean response {:.2e}", g.msd,
                      g.chi));
  CHECK(g.msd < 1e-6);
  CHECK(g.chi < 1e-6);
  CHECK(g.temperatures);
}

TEST_CASE("run_fdt with an engine refuses what it cannot honour") {
  const auto start = sheared_start(0.3, 0.0);
  auto p = small_run("refused.h5");
  // An engine that writes no checkpoints (the test's scaled one) cannot stop and continue.
  const auto factory = cli::lammps_engine_factory();
  const fdt_engine_factory unsaved{
      "scaled", [&](const particle_state& s, const lees_edwards_box& box, const contact_parameters& contact,
                    double step_dt, std::uint64_t step, double time) -> std::unique_ptr<fdt_engine> {
        return std::make_unique<scaled_force_engine>(factory.start(s, box, contact, step_dt, step, time), 1.0);
      },
      {}};
  p.control.stop_after_steps = 100;
  CHECK_THROWS_WITH_AS(run_fdt(start, p, {}, unsaved), doctest::Contains("stop_after_steps = 100"),
                       std::invalid_argument);
  p.control.stop_after_steps = 0;
  p.contact.damping = "constant";
  CHECK_THROWS_WITH_AS(run_fdt(start, p, {}, cli::lammps_engine_factory()),
                       doctest::Contains("contact.damping = 'constant' (accepted: none, viscoelastic"),
                       std::invalid_argument);
}

TEST_CASE("a fork is from_fork_data(fork_data()): the same bits, springs included") {
  const auto start = sheared_start(0.3, 0.0);
  lees_edwards_box box = start.box;
  box.set_shear_rate(rate);
  lammps_dynamics parent(start.state, box, options_for(0.3, true));
  parent.advance(300);
  auto a = parent.fork();
  auto b = lammps_dynamics::from_fork_data(parent.fork_data(), parent.options());
  const auto data = a.fork_data();  // a fork that has not stepped gives back what it was made from
  const auto given = parent.fork_data();
  CHECK(data.springs == given.springs);
  CHECK(data.spring_values == given.spring_values);
  CHECK((data.state.x.array() == given.state.x.array()).all());
  CHECK((data.state.f.array() == given.state.f.array()).all());
  CHECK(data.contact_numbers == given.contact_numbers);
  a.advance(400);
  b.advance(400);
  CHECK((a.state().x.array() == b.state().x.array()).all());
  CHECK((a.state().v.array() == b.state().v.array()).all());
  CHECK((a.state().w.array() == b.state().w.array()).all());
  CHECK(a.totals().virial == b.totals().virial);
  const auto sa = a.tangential_springs(), sb = b.tangential_springs();
  REQUIRE(sa.size() == sb.size());
  CHECK(!sa.empty());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    CHECK(sa[k].i == sb[k].i);
    CHECK(sa[k].j == sb[k].j);
    CHECK((sa[k].xi.array() == sb[k].xi.array()).all());
  }
}

namespace {

// A short experiment for the restart checks: windows of 200 steps (8 lags of 25), 3 origins,
// one force, twin runs, a 100-step transient: 1300 steps per trajectory.
fdt_parameters restart_run(double mu, const std::string& output) {
  auto p = small_run(output);
  p.contact = law(mu, true);
  p.transient_strain = 100 * rate * dt;
  p.window_strain = 200 * rate * dt;
  p.lags = 8;
  p.origins = 3;
  p.health.every = 50;
  return p;
}

bool same_number(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Files every rank reads: one directory for all ranks of one mpirun (their parent), apart from
// a run on another rank count (ctest may run test_lammps_fdt and _mpi2 at once).
std::string shared_file(const std::string& name) {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  const auto dir = std::filesystem::temp_directory_path() /
                   fmt::format("edwards_test_lammps_restart_{}_np{}", ::getppid(), size ? size : "1");
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Rank 0 writes the checkpoint and the output after the last collective call of a run: the
// other ranks wait for it before they read (in the program a restart is a new process).
void wait_for_rank0() {
#ifdef EDWARDS_TEST_MPI
  int up = 0;
  MPI_Initialized(&up);
  if (up) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

}  // namespace

TEST_CASE("run_fdt through the LAMMPS backend: stopped and restarted, every dataset bit-identical") {
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  const bool root = !rank || std::atoi(rank) == 0;
  const auto start = sheared_start(0.3, 0.0);
  for (const double mu : {0.0, 0.3}) {
    CAPTURE(mu);
    const auto tag = std::to_string(static_cast<int>(mu * 10));
    auto p = restart_run(mu, "restart_whole" + tag + ".h5");
    // Frictional: two trajectories (each runs on to its own window boundary at a stop).
    if (mu > 0.0) p.trajectories = 2;
    const auto engine = cli::lammps_engine_factory(options_for(mu, true));
    const auto whole = run_fdt(start, p, {}, engine);
    REQUIRE(!whole.interrupted);
    CHECK(whole.steps_total == p.trajectories * (100 + 3 * 200 * 2));

    // Stops asked for inside the transient (50) and then every 250 steps (inside branches and
    // unperturbed windows): each is taken at the next window boundary, where the run continues
    // in a fork anyway; each restart builds that fork from the checkpoint.
    p.output = shared_file("restart_part" + tag + ".h5");
    p.checkpoint = shared_file("restart_part" + tag + ".ckpt.h5");
    p.control.stop_after_steps = 50;
    auto part = run_fdt(start, p, {}, engine);
    wait_for_rank0();
    CHECK(part.interrupted);
    CHECK(part.steps_total == p.trajectories * 100);  // the end of the transient
    int restarts = 0;
    while (part.interrupted && restarts < 20) {
      p.control.stop_after_steps = 250;
      part = resume_fdt(p.checkpoint, p, {}, engine);
      wait_for_rank0();
      ++restarts;
    }
    CHECK(restarts == (mu > 0.0 ? 7 : 4));
    CHECK(part.steps_total == whole.steps_total);
    if (!root) continue;
    const auto diff = test::differing_datasets(scratch("restart_whole" + tag + ".h5").string(), p.output);
    for (const auto& d : diff) MESSAGE("differs: " << d);
    CHECK(diff.empty());
    CHECK(same_number(whole.pressure, part.pressure));
    REQUIRE(whole.per_force.size() == part.per_force.size());
    for (std::size_t j = 0; j < whole.per_force.size(); ++j)
      for (std::size_t c = 0; c < whole.per_force[j].fdt.components.size(); ++c) {
        const auto& t0 = whole.per_force[j].fdt.components[c].temperature;
        const auto& t1 = part.per_force[j].fdt.components[c].temperature;
        CHECK(same_number(t0.value, t1.value));
        CHECK(same_number(t0.error, t1.error));
      }
  }
}

TEST_CASE("resume_fdt refuses a checkpoint of the other engine") {
  const auto start = sheared_start(0.3, 0.0);
  auto p = restart_run(0.0, "refused_native.h5");
  p.control.stop_after_steps = 10;
  run_fdt(start, p, {});
  const auto native_ckpt = default_checkpoint_path(p.output);
  CHECK_THROWS_WITH_AS(resume_fdt(native_ckpt, p, {}, cli::lammps_engine_factory()),
                       doctest::Contains("a native fdt checkpoint"), std::invalid_argument);
  p.output = shared_file("refused_engine.h5");
  run_fdt(start, p, {}, cli::lammps_engine_factory(options_for(0.0, true)));
  wait_for_rank0();
  CHECK_THROWS_WITH_AS(resume_fdt(default_checkpoint_path(p.output), p, {}), doctest::Contains("written by fdt with an engine"),
                       std::invalid_argument);
}
