#pragma once
// Internal to the population experiment's replica-exchange sampler (exchange*.cpp): the member of a
// ladder (x0 and its blocked state), what a start's chain carries between sweeps, and the
// functions that make, measure, diagnose and checkpoint it. Why the sampler and what it samples:
// exchange.cpp.
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "detail.hpp"
#include "edwards/analysis/ball_move.hpp"
#include "edwards/analysis/replica_exchange.hpp"
#include "edwards/ensembles/fire_minimizer.hpp"

namespace edwards::population_detail {

inline constexpr double refused_energy = std::numeric_limits<double>::infinity();
// x0 stays where every pair overlaps by less than this fraction of the smaller radius: the
// centres stay apart, so Hertz forces stay finite and the contact normals defined. (0.45, the
// random start's own cap, refused 9 in 10 moves of random starts: many of their pairs sit at it.)
inline constexpr double overlap_cap = 0.9;
// The stream of the moves' normals (their seeds are already mixed per sweep, ladder and level).
inline constexpr std::uint64_t move_stream = 0x6d6f7665ULL;

// How a member proposes its trial (population_parameters::exchange_move): a Gaussian step of every
// grain of x0, of one grain, of m grains one after another (each kept only within the overlap
// cap), or a point of the radius-ball about J(x0). The step of all but the ball adapts during the
// burn-in, up to max_step smaller radii (one grain may move past its neighbours; all of them
// together cannot); a ball move has no step.
enum class move_kind { walk, grain, grains, ball };
inline move_kind move_kind_of(const std::string& name) {
  if (name == "grain") return move_kind::grain;
  if (name == "grains") return move_kind::grains;
  return name == "ball" ? move_kind::ball : move_kind::walk;
}
inline bool adapts_step(move_kind m) { return m != move_kind::ball; }
inline double max_step(move_kind m) { return m == move_kind::grain || m == move_kind::grains ? 2.0 : 0.5; }
// The most single-grain moves a `grains` trial makes: ten per grain, enough for x0 to forget itself
// in one trial where the energy does not hold it (a hot level); each costs O(N) distances against
// the ~10^4 force evaluations of the trial's FIRE.
inline std::uint64_t max_grain_moves(Eigen::Index grains) { return 10 * static_cast<std::uint64_t>(grains); }

// What every member of a start shares, and counters of the work (integer sums: the same
// whatever the thread count).
struct chain_setup {
  particle_state grains;  // species, radii, masses, ids; positions unused
  // Per ladder: its cell (frozen), and the x0 it starts from. The shear's frames each have their
  // own Lees-Edwards offset, so a frame's ladder keeps that frame's cell.
  std::vector<lees_edwards_box> box;
  std::vector<Eigen::Matrix3Xd> first_x0;
  auxiliary_field field;
  auxiliary_langevin_parameters sampler;
  fire_parameters fire;
  std::vector<double> step;  // per level, per coordinate, a length (adapted during the burn-in)
  // `grains` moves: per level, the single-grain moves of a trial (adapted during the burn-in), and
  // the trials that kept none of them (refused within the cap, FIRE not run), counted per level.
  std::vector<std::uint64_t> grain_moves;
  mutable std::vector<std::atomic<std::uint64_t>> capped;
  double radius = 0.0;       // > 0: x0 within this rms distance per coordinate of J(x0), a length
  double stress_field = 0.0; // h of the prior exp(h tau_J), 1 / energy
  move_kind move = move_kind::walk;
  // Refused: x0 overlapping beyond the cap, FIRE not converged, a stress-free end, or x0 too far
  // from its J.
  mutable std::atomic<std::uint64_t> trials{0}, refused_overlap{0}, refused_fire{0}, refused_unjammed{0}, fire_steps{0};
  mutable std::atomic<std::uint64_t> refused_far{0}, refused_reverse{0};
};

// The rms distance per coordinate between two configurations of the cell (nearest images).
inline double rms_distance(const lees_edwards_box& box, const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) s += box.minimum_image(vec3(a.col(i) - b.col(i))).squaredNorm();
  return std::sqrt(s / static_cast<double>(a.size()));
}

// Whether grain g of x overlaps no other grain beyond the cap.
inline bool separable_grain(const chain_setup& c, const lees_edwards_box& box, const Eigen::Matrix3Xd& x, Eigen::Index g) {
  const auto& r = c.grains.radius;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    if (j == g) continue;
    const double gap = box.minimum_image(vec3(x.col(g) - x.col(j))).norm() - (r[g] + r[j]);
    if (gap < -overlap_cap * std::min(r[g], r[j])) return false;
  }
  return true;
}

inline bool separable(const chain_setup& c, const lees_edwards_box& box, const Eigen::Matrix3Xd& x) {
  const auto& r = c.grains.radius;
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    for (Eigen::Index j = i + 1; j < x.cols(); ++j) {
      const double gap = box.minimum_image(vec3(x.col(i) - x.col(j))).norm() - (r[i] + r[j]);
      if (gap < -overlap_cap * std::min(r[i], r[j])) return false;
    }
  return true;
}

class blocked_member {
 public:
  blocked_member() = default;
  // x0 and its blocked state: FIRE from x0 (a fresh field each time, so J is a function of x0
  // alone); refused (energy +infinity) when x0 overlaps too much or FIRE ends short of a jammed
  // force balance.
  blocked_member(const chain_setup& c, std::size_t ladder, Eigen::Matrix3Xd x0)
      : setup_(&c), ladder_(ladder), x0_(std::move(x0)) {
    ++c.trials;
    const auto& box = c.box[ladder];
    if (!separable(c, box, x0_)) {
      ++c.refused_overlap;
      return;
    }
    particle_state s = c.grains;
    s.x = x0_;
    s.v.setZero();
    s.w.setZero();
    s.f.setZero();
    s.torque.setZero();
    s.image.setZero();
    auto d = std::make_shared<sampler>(std::move(s), box, c.field, c.sampler);
    const auto fr = fire_minimize(d->state(), d->box(), d->field(), c.fire);
    c.fire_steps += fr.steps;
    d->compute_forces();
    if (!fr.converged || fr.stress_free) {
      ++(fr.stress_free ? c.refused_unjammed : c.refused_fire);
      return;
    }
    const double e = d->energy();
    tau_ = -yz_virial(d->totals());
    const bool far = c.radius > 0.0 && rms_distance(box, x0_, d->state().x) > c.radius;
    j_ = std::move(d);  // kept even when far: the chains' first x0 is moved onto it
    if (far) {
      ++c.refused_far;
      return;
    }
    e_ = e;
  }

  [[nodiscard]] double energy() const { return e_; }
  // The T*-independent prior of J: h tau_J, tau = -sigma_yz V its contacts' yz force moment.
  [[nodiscard]] double log_prior() const { return setup_ != nullptr ? setup_->stress_field * tau_ : 0.0; }
  [[nodiscard]] const Eigen::Matrix3Xd& x0() const { return x0_; }
  [[nodiscard]] const sampler& blocked() const { return *j_; }
  // FIRE ended in a jammed force balance (blocked() exists), though x0 may be refused as too far.
  [[nodiscard]] bool mapped() const { return j_ != nullptr; }

  [[nodiscard]] blocked_member propose(std::uint64_t seed, std::size_t level) const {
    if (setup_->move == move_kind::walk) return {*setup_, ladder_, walk_step(seed, level)};
    // A `grain` move is a run of one (its grain_moves stay 1: only `grains` adapts them).
    if (setup_->move == move_kind::grain || setup_->move == move_kind::grains) {
      auto x = grain_run(seed, level);
      if (x) return {*setup_, ladder_, std::move(*x)};
      ++setup_->trials;  // none of the single-grain moves was kept: refused, as an overlapping x0 is
      ++setup_->refused_overlap;
      ++setup_->capped[level];
      blocked_member refused = *this;
      refused.e_ = refused_energy;
      return refused;
    }
    blocked_member trial(*setup_, ladder_, ball_point(seed));
    // The trial's own confinement was tested when it was mapped (refused_far); the reverse move
    // must exist too (analysis/ball_move.hpp).
    if (std::isfinite(trial.e_) &&
        !ball_move::reverse_move_exists(rms_distance(setup_->box[ladder_], x0_, trial.j_->state().x), setup_->radius)) {
      ++setup_->refused_reverse;
      trial.e_ = refused_energy;
    }
    return trial;
  }

 private:
  // x0 + the level's step * (a standard normal per coordinate), wrapped into the cell.
  [[nodiscard]] Eigen::Matrix3Xd walk_step(std::uint64_t seed, std::size_t level) const {
    const double step = setup_->step[level];
    const counter_rng rng(seed);
    Eigen::Matrix3Xd x = x0_;
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      const auto z = rng.normal4(0, static_cast<std::uint64_t>(i), move_stream);
      x.col(i) += step * Eigen::Vector3d(z.z[0], z.z[1], z.z[2]);
    }
    return wrapped(std::move(x));
  }
  // The level's grain_moves single-grain moves in turn, each of one grain chosen uniformly by the
  // level's step * (a standard normal per coordinate), kept only if that grain then overlaps no
  // other beyond the cap: each is a Metropolis step of the flat measure over capped x0, so each is
  // a symmetric kernel and so is their product; Metropolis on E(J) after it stays exact. The energy
  // is looked at once, after all of them, so where it does not hold x0 (hot levels) one trial
  // carries x0 as far as many `grain` trials, for the price of one FIRE. Move i draws its grain
  // from counter (2i + 1, 0) and its normal from (2i, grain). One move (a `grain` trial) is
  // symmetric on its own and lets one grain move past its neighbours, which 3N coordinates together
  // cannot without overlapping. Empty when no move was kept (x0' = x0: nothing to map).
  [[nodiscard]] std::optional<Eigen::Matrix3Xd> grain_run(std::uint64_t seed, std::size_t level) const {
    const double step = setup_->step[level];
    const auto& box = setup_->box[ladder_];
    const counter_rng rng(seed);
    Eigen::Matrix3Xd x = x0_;
    const auto n = static_cast<double>(x.cols());
    bool kept = false;
    for (std::uint64_t i = 0; i < setup_->grain_moves[level]; ++i) {
      const auto g = std::min<Eigen::Index>(x.cols() - 1, static_cast<Eigen::Index>(rng.uniform4(2 * i + 1, 0, move_stream).u[0] * n));
      const auto z = rng.normal4(2 * i, static_cast<std::uint64_t>(g), move_stream);
      const vec3 before = x.col(g);
      Eigen::Vector3d xi = before + step * Eigen::Vector3d(z.z[0], z.z[1], z.z[2]), v = Eigen::Vector3d::Zero();
      Eigen::Vector3i image = Eigen::Vector3i::Zero();
      box.wrap(xi, v, image);
      x.col(g) = xi;
      if (separable_grain(*setup_, box, x, g)) kept = true;
      else x.col(g) = before;
    }
    if (!kept) return std::nullopt;
    return x;
  }
  // J(x0) + a point uniform in the ball of rms radius `radius` per coordinate (Euclidean radius
  // radius * sqrt(3N)), wrapped into the cell.
  [[nodiscard]] Eigen::Matrix3Xd ball_point(std::uint64_t seed) const {
    Eigen::Matrix3Xd x = j_->state().x;
    const auto u = ball_move::unit_ball_point(seed, move_stream, static_cast<std::size_t>(x.size()));
    const double r = setup_->radius * std::sqrt(static_cast<double>(x.size()));
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] += r * u[static_cast<std::size_t>(i)];
    return wrapped(std::move(x));
  }
  [[nodiscard]] Eigen::Matrix3Xd wrapped(Eigen::Matrix3Xd x) const {
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), xi = x.col(i);
      Eigen::Vector3i image = Eigen::Vector3i::Zero();
      setup_->box[ladder_].wrap(xi, v, image);
      x.col(i) = xi;
    }
    return x;
  }

  const chain_setup* setup_ = nullptr;
  std::size_t ladder_ = 0;
  Eigen::Matrix3Xd x0_;
  std::shared_ptr<const sampler> j_;
  double e_ = refused_energy;
  double tau_ = 0.0;
};
static_assert(exchange_member<blocked_member>);

using exchanger = replica_exchange<blocked_member>;

// One start's chain and what it measured so far.
struct chain_run {
  std::unique_ptr<chain_setup> setup;
  std::optional<exchanger> rx;
  // Per level, one row per ladder for every sweep after the burn-in, in sweep order: row i is
  // ladder i % L of the (i / L)-th measured sweep (L ladders).
  std::vector<Eigen::MatrixXd> rows;
  Eigen::MatrixXd initial;                           // the ladders' starting blocked states
};

// The run between two sweeps: the starts finished (in `base`, as the annealing sampler keeps
// them) and the chain under way.
struct exchange_run {
  population_run base;
  std::optional<chain_run> chain;
  std::vector<exchange_start_diagnostics> diagnostics;  // of the finished starts
};

// exchange_chain.cpp: the setup of a start, its first members, the measurement of a sweep and the
// diagnostics of a chain.
std::unique_ptr<chain_setup> make_setup(const population_parameters& p, const io::loaded_packing& packing,
                                        const std::string& start, std::size_t levels);
std::vector<double> temperatures_of(const std::vector<endpoint_plan>& endpoints);
std::vector<blocked_member> starting_members(const population_parameters& p, const std::string& start,
                                             const io::loaded_packing& packing, const chain_setup& c);
void measure_sweep(chain_run& ch, const population_parameters& p);
exchange_start_diagnostics diagnose_chain(const chain_run& ch, const std::string& start, const population_parameters& p);

// exchange_checkpoint.cpp: a chain and the finished starts' diagnostics in a checkpoint's archive.
std::uint64_t chain_seed(const population_parameters& p, std::size_t start_index);
void save_chain(const chain_run& ch, archive& a);
chain_run restore_chain(const archive& a, const population_parameters& p, const io::loaded_packing& packing,
                        const std::vector<double>& temps, std::size_t start_index, const std::string& start_name);
void save_diagnostics(const std::vector<exchange_start_diagnostics>& ds, archive& a);
std::vector<exchange_start_diagnostics> restore_diagnostics(const archive& a, std::size_t starts);

}  // namespace edwards::population_detail
