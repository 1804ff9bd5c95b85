// The population experiment's second sampler: replica exchange over blocked states
// (population_parameters::exchange_sweeps; the generic sampler is analysis/replica_exchange.hpp).
//
// Why a second sampler. The auxiliary model's dynamics does not reach its T_aux -> 0 limit in
// equilibrium: E_block freezes near T_aux ~ 1e-9 (docs/tutorial.md 4b), so what the schedule
// produces is the inherent structure of the liquid at T* and depends on the ramp rate, and the
// fluctuation check fails at every T*. A Markov chain whose states are blocked states from the
// start does not have that limit to take: x0 (any configuration of the cell) is moved by a
// symmetric Gaussian step and mapped to its blocked state J(x0) by FIRE, and Metropolis on
// E(J(x0)) / T* samples x0 with weight exp(-E(J(x0)) / T*), hence blocked states with weight
// V(J) exp(-E_J / T*), V(J) the volume of J's basin under FIRE. The fluctuation relation holds
// exactly for that measure (V does not depend on T*), so the check tests convergence, not a
// limit; the two starts (random x0, the shear's frames) test that the chains forgot them.
//
// The run: for each start, `replicas` ladders of the curve's T* levels, all members of a ladder
// starting from the same x0; exchange_sweeps sweeps; rows measured at every sweep after the
// burn-in, one per ladder and level, families = ladders. Checkpoints between sweeps save every
// member's x0 and the chain's record; a restart rebuilds J(x0) by the same FIRE (a pure function
// of x0), so it continues bit for bit.
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "detail.hpp"
#include "edwards/analysis/replica_exchange.hpp"
#include "edwards/core/parallel.hpp"
#include "edwards/ensembles/fire_minimizer.hpp"
#include "edwards/io/snapshot.hpp"
#include "edwards/protocols/run_output.hpp"

namespace edwards::population_detail {

namespace {

constexpr double refused_energy = std::numeric_limits<double>::infinity();
// x0 stays where every pair overlaps by less than this fraction of the smaller radius: the
// centres stay apart, so Hertz forces stay finite and the contact normals defined. (0.45, the
// random start's own cap, refused 9 in 10 moves of random starts: many of their pairs sit at it.)
constexpr double overlap_cap = 0.9;
// The stream of the moves' normals (their seeds are already mixed per sweep, ladder and level).
constexpr std::uint64_t move_stream = 0x6d6f7665ULL;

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
  // Refused: x0 overlapping beyond the cap, FIRE not converged, or a stress-free end.
  mutable std::atomic<std::uint64_t> trials{0}, refused_overlap{0}, refused_fire{0}, refused_unjammed{0}, fire_steps{0};
  [[nodiscard]] std::uint64_t refused() const { return refused_overlap + refused_fire + refused_unjammed; }
};

bool separable(const chain_setup& c, const lees_edwards_box& box, const Eigen::Matrix3Xd& x) {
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
    e_ = d->energy();
    j_ = std::move(d);
  }

  [[nodiscard]] double energy() const { return e_; }
  [[nodiscard]] const Eigen::Matrix3Xd& x0() const { return x0_; }
  [[nodiscard]] const sampler& blocked() const { return *j_; }

  // x0 + the level's step * (a standard normal per coordinate), wrapped into the cell.
  [[nodiscard]] blocked_member propose(std::uint64_t seed, std::size_t level) const {
    const double step = setup_->step[level];
    const counter_rng rng(seed);
    Eigen::Matrix3Xd x = x0_;
    for (Eigen::Index i = 0; i < x.cols(); ++i) {
      const auto z = rng.normal4(0, static_cast<std::uint64_t>(i), move_stream);
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      Eigen::Vector3i image = Eigen::Vector3i::Zero();
      Eigen::Vector3d xi = x.col(i) + step * Eigen::Vector3d(z.z[0], z.z[1], z.z[2]);
      setup_->box[ladder_].wrap(xi, v, image);
      x.col(i) = xi;
    }
    return {*setup_, ladder_, std::move(x)};
  }

 private:
  const chain_setup* setup_ = nullptr;
  std::size_t ladder_ = 0;
  Eigen::Matrix3Xd x0_;
  std::shared_ptr<const sampler> j_;
  double e_ = refused_energy;
};
static_assert(exchange_member<blocked_member>);

using exchanger = replica_exchange<blocked_member>;

// One start's chain and what it measured so far.
struct chain_run {
  std::unique_ptr<chain_setup> setup;
  std::optional<exchanger> rx;
  std::vector<Eigen::MatrixXd> rows;                 // per level
  std::vector<std::vector<double>> row_sweep;        // per level: the sweep of each row
  std::vector<double> last_energy;                   // [ladder * levels + level] at the last measured sweep
  std::vector<std::uint64_t> new_states, measured;   // per level
  Eigen::MatrixXd initial;                           // the ladders' starting blocked states
};

// The cells and starting x0 of a start's ladders: random configurations in the input's cell (the
// next seed when FIRE refuses one, decided later), or the shear's frames spread over the
// trajectory, each in its own cell (the input state when there is no trajectory).
void starting_points(chain_setup& c, const population_parameters& p, const std::string& start,
                     const io::loaded_packing& packing) {
  lees_edwards_box cell = packing.box;
  cell.set_shear_rate(0.0);
  c.box.assign(p.replicas, cell);
  c.first_x0.assign(p.replicas, packing.state.x);
  if (start != "shear" || p.shear_trajectory.empty()) return;
  const int usable = io::snapshot_frames(p.shear_trajectory) - 1;  // frame 0 is where the shear started
  for (std::size_t l = 0; l < p.replicas && usable > 0; ++l) {
    auto frame = io::read_snapshot(p.shear_trajectory, 1 + static_cast<int>((static_cast<long>(l) * usable) /
                                                                             static_cast<long>(p.replicas)));
    frame.box.set_shear_rate(0.0);
    c.box[l] = frame.box;
    c.first_x0[l] = frame.state.x;
  }
}

std::unique_ptr<chain_setup> make_setup(const population_parameters& p, const io::loaded_packing& packing,
                                        const std::string& start, std::size_t levels) {
  auto c = std::make_unique<chain_setup>();
  c->grains = packing.state;
  starting_points(*c, p, start, packing);
  c->field = make_field(p);
  c->sampler.t_star = c->sampler.t_aux = p.quench_temperature;
  c->sampler.dt = p.dt;
  c->sampler.dt_safety = p.dt_safety;
  c->fire.max_steps = std::max<std::uint64_t>(1, p.minimize_steps);
  c->fire.force_tolerance = 0.5 * p.blocked_tolerance;
  c->step.assign(levels, p.exchange_step * packing.state.radius.minCoeff());
  return c;
}

std::vector<double> temperatures_of(const std::vector<endpoint_plan>& endpoints) {
  std::vector<double> t;
  for (const auto& e : endpoints) t.push_back(e.t_star);
  return t;
}

// The first member of every ladder: its x0 mapped by FIRE (random starts: the next seed when FIRE
// refuses one).
std::vector<blocked_member> starting_members(const population_parameters& p, const std::string& start,
                                             const io::loaded_packing& packing, const chain_setup& c) {
  std::vector<blocked_member> first(p.replicas);
  parallel_for(p.replicas, [&](std::size_t l) {
    for (std::uint64_t attempt = 0; attempt < 100; ++attempt) {
      Eigen::Matrix3Xd x0 =
          start == "random"
              ? random_configuration(packing.state, c.box[l], population::replica_seed(p.seed, 7000 + attempt, l)).x
              : c.first_x0[l];
      first[l] = blocked_member(c, l, std::move(x0));
      if (std::isfinite(first[l].energy()) || start != "random") break;
    }
  });
  for (std::size_t l = 0; l < first.size(); ++l)
    if (!std::isfinite(first[l].energy()))
      throw std::invalid_argument(fmt::format(
          "population: the {} start's ladder {} has no jammed blocked state to begin from (FIRE from its x0 ended short "
          "of force balance within minimize_steps = {}, or stress-free); accepted: a packing dense enough to jam, or a "
          "larger --minimize-steps",
          start, l, p.minimize_steps));
  return first;
}

// One row per ladder of the members at `level` (measure_rows: E, pressure, z, shear stress, P(f)).
Eigen::MatrixXd rows_at(const exchanger& rx, std::size_t level, const population_parameters& p) {
  std::vector<sampler> states;
  std::vector<std::uint64_t> family;
  for (std::size_t l = 0; l < rx.ladders().size(); ++l) {
    states.push_back(rx.member(l, level).blocked());
    family.push_back(l);
  }
  return measure_rows(states, family, states, p.blocked_tolerance, false);
}

void append_rows(Eigen::MatrixXd& to, const Eigen::MatrixXd& rows) {
  const auto n = to.rows();
  to.conservativeResize(n + rows.rows(), population_columns);
  to.bottomRows(rows.rows()) = rows;
}

void measure_sweep(chain_run& ch, const population_parameters& p) {
  const auto& rx = *ch.rx;
  const std::size_t levels = rx.temperatures().size(), ladders = rx.ladders().size();
  for (std::size_t k = 0; k < levels; ++k) {
    const auto rows = rows_at(rx, k, p);
    append_rows(ch.rows[k], rows);
    for (std::size_t l = 0; l < ladders; ++l) {
      ch.row_sweep[k].push_back(static_cast<double>(rx.sweeps()));
      double& last = ch.last_energy[l * levels + k];
      const double e = rx.member(l, k).energy();
      if (ch.measured[k] >= ladders && e != last) ++ch.new_states[k];
      last = e;
      ++ch.measured[k];
    }
  }
}

// Mean E over the measured rows with sweep in (from, to], by ladder, and its error over ladders.
estimate half_mean(const chain_run& ch, std::size_t k, double from, double to) {
  const auto& r = ch.rows[k];
  std::map<double, std::pair<double, double>> by_ladder;
  for (Eigen::Index i = 0; i < r.rows(); ++i) {
    const double s = ch.row_sweep[k][static_cast<std::size_t>(i)];
    if (s <= from || s > to) continue;
    auto& [sum, n] = by_ladder[r(i, col_family)];
    sum += r(i, col_energy);
    n += 1.0;
  }
  std::vector<double> means;
  for (const auto& [id, sn] : by_ladder) means.push_back(sn.first / sn.second);
  if (means.size() < 2) return {std::nan(""), std::nan("")};
  double m = 0.0;
  for (double v : means) m += v / static_cast<double>(means.size());
  double s2 = 0.0;
  for (double v : means) s2 += (v - m) * (v - m);
  return {m, std::sqrt(s2 / (static_cast<double>(means.size()) * static_cast<double>(means.size() - 1)))};
}

exchange_start_diagnostics diagnose_chain(const chain_run& ch, const std::string& start, const population_parameters& p) {
  const auto& rx = *ch.rx;
  const auto& rec = rx.record();
  exchange_start_diagnostics d;
  d.start = start;
  d.sweeps = rec.sweeps;
  d.trials = ch.setup->trials;
  d.refused_overlap = ch.setup->refused_overlap;
  d.refused_fire = ch.setup->refused_fire;
  d.refused_unjammed = ch.setup->refused_unjammed;
  d.fire_steps = ch.setup->fire_steps;
  for (auto t : rec.traversals) d.traversals += t;
  const double burn = std::floor(p.exchange_burn_in * static_cast<double>(p.exchange_sweeps));
  const double mid = burn + 0.5 * (static_cast<double>(p.exchange_sweeps) - burn);
  for (std::size_t k = 0; k < rx.temperatures().size(); ++k) {
    exchange_level_diagnostics lv;
    lv.t_star = rx.temperatures()[k];
    lv.step = ch.setup->step[k] / ch.setup->grains.radius.minCoeff();
    lv.move_acceptance = rec.moves[k].rate();
    const auto ladders = rx.ladders().size();
    const double changes_possible = static_cast<double>(ch.measured[k]) - static_cast<double>(ladders);
    lv.new_state_fraction = changes_possible > 0.0 ? static_cast<double>(ch.new_states[k]) / changes_possible : 0.0;
    if (k < rec.swaps.size()) lv.swap_acceptance = rec.swaps[k].rate();
    lv.first_half = half_mean(ch, k, burn, std::floor(mid));
    lv.second_half = half_mean(ch, k, std::floor(mid), 1e300);
    const double err = std::hypot(lv.first_half.error, lv.second_half.error);
    if (err > 0.0) lv.stationarity_z = (lv.second_half.value - lv.first_half.value) / err;
    d.levels.push_back(lv);
  }
  return d;
}


// The run between two sweeps: the starts finished (in `base`, as the annealing sampler keeps
// them) and the chain under way.
struct exchange_run {
  population_run base;
  std::optional<chain_run> chain;
  std::vector<exchange_start_diagnostics> diagnostics;  // of the finished starts
};

std::uint64_t chain_seed(const population_parameters& p, std::size_t start_index) {
  return population::replica_seed(p.seed, 8000 + start_index, 0);
}

Eigen::MatrixXd row_of(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), 1, static_cast<Eigen::Index>(v.size()));
}
std::vector<double> vector_of(const Eigen::MatrixXd& m) { return {m.data(), m.data() + m.size()}; }

void save_chain(const chain_run& ch, archive& a) {
  const auto& rx = *ch.rx;
  const auto& rec = rx.record();
  const std::size_t levels = rx.temperatures().size(), ladders = rx.ladders().size();
  std::vector<std::int64_t> walker, last_end, counts;
  for (std::size_t l = 0; l < ladders; ++l)
    for (std::size_t k = 0; k < levels; ++k) {
      walker.push_back(static_cast<std::int64_t>(rec.walker[l][k]));
      last_end.push_back(rec.last_end[l][k]);
      a.put(fmt::format("exchange.x0.{}.{}", l, k), Eigen::MatrixXd(rx.member(l, k).x0()));
    }
  for (const auto& m : rec.moves) counts.push_back(static_cast<std::int64_t>(m.attempted)), counts.push_back(static_cast<std::int64_t>(m.accepted));
  for (const auto& m : rec.swaps) counts.push_back(static_cast<std::int64_t>(m.attempted)), counts.push_back(static_cast<std::int64_t>(m.accepted));
  a.put_integers("exchange.walker", walker);
  a.put_integers("exchange.last_end", last_end);
  a.put_integers("exchange.counts", counts);
  a.put_integers("exchange.traversals", std::vector<std::int64_t>(rec.traversals.begin(), rec.traversals.end()));
  a.put_integers("exchange.work", {static_cast<std::int64_t>(rec.sweeps), static_cast<std::int64_t>(ch.setup->trials.load()),
                                   static_cast<std::int64_t>(ch.setup->refused_overlap.load()),
                                   static_cast<std::int64_t>(ch.setup->refused_fire.load()),
                                   static_cast<std::int64_t>(ch.setup->refused_unjammed.load()),
                                   static_cast<std::int64_t>(ch.setup->fire_steps.load())});
  a.put_integers("exchange.new_states", std::vector<std::int64_t>(ch.new_states.begin(), ch.new_states.end()));
  a.put_integers("exchange.measured", std::vector<std::int64_t>(ch.measured.begin(), ch.measured.end()));
  a.put("exchange.last_energy", row_of(ch.last_energy));
  a.put("exchange.step", row_of(ch.setup->step));
  a.put("exchange.initial", ch.initial);
  for (std::size_t k = 0; k < levels; ++k) {
    a.put(fmt::format("exchange.rows.{}", k), ch.rows[k]);
    a.put(fmt::format("exchange.row_sweep.{}", k), row_of(ch.row_sweep[k]));
  }
}

chain_run restore_chain(const archive& a, const population_parameters& p, const io::loaded_packing& packing,
                        const std::vector<double>& temps, std::size_t start_index, const std::string& start_name) {
  chain_run ch;
  const std::size_t levels = temps.size(), ladders = p.replicas;
  ch.setup = make_setup(p, packing, start_name, levels);
  ch.setup->step = vector_of(a.matrix("exchange.step", 1, static_cast<Eigen::Index>(levels)));
  std::vector<std::vector<blocked_member>> l(ladders, std::vector<blocked_member>(levels));
  parallel_for(ladders * levels, [&](std::size_t i) {
    l[i / levels][i % levels] =
        blocked_member(*ch.setup, i / levels,
                       Eigen::Matrix3Xd(a.matrix(fmt::format("exchange.x0.{}.{}", i / levels, i % levels), 3, -1)));
  });
  for (std::size_t i = 0; i < ladders * levels; ++i)
    if (!std::isfinite(l[i / levels][i % levels].energy()))
      throw std::invalid_argument(fmt::format("checkpoint: exchange member {}.{} does not map to a blocked state; the "
                                              "checkpoint is not of this run (or of this build)", i / levels, i % levels));
  const auto walker = a.get_integers("exchange.walker"), last_end = a.get_integers("exchange.last_end");
  const auto counts = a.get_integers("exchange.counts"), trav = a.get_integers("exchange.traversals");
  const auto work = a.get_integers("exchange.work");
  if (walker.size() != ladders * levels || last_end.size() != ladders * levels || counts.size() != 4 * levels - 2 ||
      trav.size() != ladders || work.size() != 6)
    throw std::invalid_argument("checkpoint: the exchange record does not have this run's ladders and levels");
  exchange_record rec;
  rec.sweeps = static_cast<std::uint64_t>(work[0]);
  rec.walker.assign(ladders, std::vector<std::uint64_t>(levels));
  rec.last_end.assign(ladders, std::vector<int>(levels));
  for (std::size_t i = 0; i < ladders * levels; ++i) {
    rec.walker[i / levels][i % levels] = static_cast<std::uint64_t>(walker[i]);
    rec.last_end[i / levels][i % levels] = static_cast<int>(last_end[i]);
  }
  for (std::size_t k = 0; k < levels; ++k)
    rec.moves.push_back({static_cast<std::uint64_t>(counts[2 * k]), static_cast<std::uint64_t>(counts[2 * k + 1])});
  for (std::size_t k = 0; k + 1 < levels; ++k)
    rec.swaps.push_back({static_cast<std::uint64_t>(counts[2 * levels + 2 * k]),
                         static_cast<std::uint64_t>(counts[2 * levels + 2 * k + 1])});
  for (auto t : trav) rec.traversals.push_back(static_cast<std::uint64_t>(t));
  ch.setup->trials = static_cast<std::uint64_t>(work[1]);
  ch.setup->refused_overlap = static_cast<std::uint64_t>(work[2]);
  ch.setup->refused_fire = static_cast<std::uint64_t>(work[3]);
  ch.setup->refused_unjammed = static_cast<std::uint64_t>(work[4]);
  ch.setup->fire_steps = static_cast<std::uint64_t>(work[5]);
  ch.rx.emplace(temps, std::move(l), chain_seed(p, start_index), std::move(rec));
  for (auto v : a.get_integers("exchange.new_states")) ch.new_states.push_back(static_cast<std::uint64_t>(v));
  for (auto v : a.get_integers("exchange.measured")) ch.measured.push_back(static_cast<std::uint64_t>(v));
  ch.last_energy = vector_of(a.matrix("exchange.last_energy", 1, static_cast<Eigen::Index>(ladders * levels)));
  ch.initial = a.matrix("exchange.initial", static_cast<Eigen::Index>(ladders), population_columns);
  for (std::size_t k = 0; k < levels; ++k) {
    ch.rows.push_back(a.matrix(fmt::format("exchange.rows.{}", k), -1, population_columns));
    ch.row_sweep.push_back(vector_of(a.matrix(fmt::format("exchange.row_sweep.{}", k), 1, -1)));
  }
  return ch;
}

// Diagnostics of the finished starts: [t_star, move, new state, swap, first half +- , second half +-, z]
// per level, and the start's counts.
void save_diagnostics(const std::vector<exchange_start_diagnostics>& ds, archive& a) {
  for (std::size_t s = 0; s < ds.size(); ++s) {
    const auto& d = ds[s];
    Eigen::MatrixXd m(static_cast<Eigen::Index>(d.levels.size()), 10);
    for (std::size_t k = 0; k < d.levels.size(); ++k) {
      const auto& lv = d.levels[k];
      m.row(static_cast<Eigen::Index>(k)) << lv.t_star, lv.move_acceptance, lv.new_state_fraction, lv.swap_acceptance,
          lv.first_half.value, lv.first_half.error, lv.second_half.value, lv.second_half.error, lv.stationarity_z, lv.step;
    }
    a.put(fmt::format("exchange.diagnostics.{}", s), std::move(m));
    a.put(fmt::format("exchange.diagnostics.{}.start", s), d.start);
    a.put_integers(fmt::format("exchange.diagnostics.{}.counts", s),
                   {static_cast<std::int64_t>(d.sweeps), static_cast<std::int64_t>(d.trials),
                    static_cast<std::int64_t>(d.refused_overlap), static_cast<std::int64_t>(d.refused_fire),
                    static_cast<std::int64_t>(d.refused_unjammed), static_cast<std::int64_t>(d.fire_steps),
                    static_cast<std::int64_t>(d.traversals)});
  }
}

std::vector<exchange_start_diagnostics> restore_diagnostics(const archive& a, std::size_t starts) {
  std::vector<exchange_start_diagnostics> ds;
  for (std::size_t s = 0; s < starts; ++s) {
    exchange_start_diagnostics d;
    d.start = a.string(fmt::format("exchange.diagnostics.{}.start", s));
    const auto c = a.get_integers(fmt::format("exchange.diagnostics.{}.counts", s));
    if (c.size() != 7) throw std::invalid_argument("checkpoint: exchange diagnostics of another shape");
    d.sweeps = static_cast<std::uint64_t>(c[0]), d.trials = static_cast<std::uint64_t>(c[1]);
    d.refused_overlap = static_cast<std::uint64_t>(c[2]), d.refused_fire = static_cast<std::uint64_t>(c[3]);
    d.refused_unjammed = static_cast<std::uint64_t>(c[4]), d.fire_steps = static_cast<std::uint64_t>(c[5]);
    d.traversals = static_cast<std::uint64_t>(c[6]);
    const auto& m = a.matrix(fmt::format("exchange.diagnostics.{}", s), -1, 10);
    for (Eigen::Index k = 0; k < m.rows(); ++k)
      d.levels.push_back({m(k, 0), m(k, 9), m(k, 1), m(k, 2), m(k, 3), {m(k, 4), m(k, 5)}, {m(k, 6), m(k, 7)}, m(k, 8)});
    ds.push_back(std::move(d));
  }
  return ds;
}

// The sampler from wherever `run` stands to its end or a stop: begin a start's chain, sweep,
// measure after the burn-in, finish the start; checkpoints between sweeps.
class exchange_machine {
 public:
  exchange_machine(exchange_run& run, run_output& out, const io::loaded_packing& packing, const population_parameters& p,
                   const io::run_metadata& meta, const population_summary& sum)
      : run_(run), out_(out), packing_(packing), p_(p), meta_(meta), sum_(sum),
        ckpt_path_(p.checkpoint.empty() ? default_checkpoint_path(p.output) : p.checkpoint),
        temps_(temperatures_of(run.base.endpoints)),
        control_(control_options(p), sweeps_done(), p.exchange_sweeps * run.base.starts.size()) {}

  bool run() {
    run_control::install_signal_handlers();
    while (!stopped_ && run_.base.start_index < run_.base.starts.size()) {
      if (!run_.chain) begin_chain();
      auto& ch = *run_.chain;
      const double burn = std::floor(p_.exchange_burn_in * static_cast<double>(p_.exchange_sweeps));
      while (ch.rx->sweeps() < p_.exchange_sweeps) {
        const auto before = ch.rx->record().moves;
        ch.rx->sweep();
        if (static_cast<double>(ch.rx->sweeps()) > burn) measure_sweep(ch, p_);
        else adapt_steps(ch, before);
        const auto done = sweeps_done();
        control_.report_now(done, 0.0);
        if (run_control::stop_requested() || control_.stop_due(done)) {
          stopped_ = true;
          break;
        }
        if (control_.checkpoint_due_now(done)) checkpoint();
      }
      if (!stopped_) finish_chain();
    }
    checkpoint();
    return run_.base.start_index >= run_.base.starts.size();
  }
  [[nodiscard]] double elapsed_seconds() const { return control_.elapsed_seconds(); }

 private:
  static run_control::options control_options(const population_parameters& p) {
    auto o = p.control;
    o.label = "population (exchange sweeps)";
    return o;
  }
  [[nodiscard]] std::uint64_t sweeps_done() const {
    return run_.base.start_index * p_.exchange_sweeps + (run_.chain ? run_.chain->rx->sweeps() : 0);
  }
  [[nodiscard]] const std::string& start_name() const { return run_.base.starts[run_.base.start_index]; }

  // During the burn-in only: each level's step grows by 20 % when more than half of its moves in
  // the sweep were accepted and shrinks by 20 % when fewer than a fifth were, within [1e-4, 0.5]
  // smaller radii. Measured sweeps keep the steps fixed (detailed balance).
  void adapt_steps(chain_run& ch, const std::vector<exchange_counts>& before) {
    const double r = packing_.state.radius.minCoeff();
    const auto& now = ch.rx->record().moves;
    for (std::size_t k = 0; k < now.size(); ++k) {
      const double tried = static_cast<double>(now[k].attempted - before[k].attempted);
      const double rate = tried > 0 ? static_cast<double>(now[k].accepted - before[k].accepted) / tried : 0.0;
      double& step = ch.setup->step[k];
      if (rate > 0.5) step *= 1.2;
      if (rate < 0.2) step /= 1.2;
      step = std::clamp(step, 1e-4 * r, 0.5 * r);
    }
  }

  void begin_chain() {
    chain_run ch;
    ch.setup = make_setup(p_, packing_, start_name(), temps_.size());
    auto first = starting_members(p_, start_name(), packing_, *ch.setup);
    std::vector<sampler> states;
    std::vector<std::uint64_t> family;
    for (std::size_t l = 0; l < first.size(); ++l) states.push_back(first[l].blocked()), family.push_back(l);
    ch.initial = measure_rows(states, family, states, p_.blocked_tolerance, false);
    std::vector<std::vector<blocked_member>> ladders;
    for (auto& m : first) ladders.emplace_back(temps_.size(), m);
    ch.rx.emplace(temps_, std::move(ladders), chain_seed(p_, run_.base.start_index));
    ch.rows.assign(temps_.size(), Eigen::MatrixXd(0, population_columns));
    ch.row_sweep.assign(temps_.size(), {});
    ch.last_energy.assign(p_.replicas * temps_.size(), 0.0);
    ch.new_states.assign(temps_.size(), 0);
    ch.measured.assign(temps_.size(), 0);
    spdlog::info("population: {} start, replica exchange: {} ladders of {} levels from T* = {:.3g} to {:.3g}; starting "
                 "blocked states <E> = {:.5g}",
                 start_name(), p_.replicas, temps_.size(), temps_.front(), temps_.back(), ch.initial.col(col_energy).mean());
    out_.append(first.front().blocked().state(), ch.setup->box.front(), run_.base.replica_steps, 0.0);
    run_.chain = std::move(ch);
  }

  void finish_chain() {
    auto& ch = *run_.chain;
    population_start_result r;
    r.start = start_name();
    r.points.push_back(make_point(start_name() + "_quench", 0.0, 0.0, ch.initial, p_));
    for (std::size_t k = 0; k < temps_.size(); ++k) {
      r.points.push_back(make_point(run_.base.endpoints[k].name, temps_[k], 0.0, ch.rows[k], p_));
      const auto& pt = r.points.back();
      spdlog::info("population: {} start, {}: T* = {:.3g}, <E> blocked = {:.5g} +- {:.2g} over {} ladders, move "
                   "acceptance {:.2f}",
                   start_name(), pt.name, pt.t_star, pt.energy.mean.value, pt.energy.mean.error, pt.families,
                   ch.rx->record().moves[k].rate());
    }
    r.finished = true;
    run_.base.results.push_back(std::move(r));
    run_.diagnostics.push_back(diagnose_chain(ch, start_name(), p_));
    run_.base.replica_steps += ch.setup->fire_steps;
    out_.append(ch.rx->member(0, 0).blocked().state(), ch.setup->box.front(), run_.base.replica_steps, 0.0);
    run_.chain.reset();
    ++run_.base.start_index;
  }

  void checkpoint() {
    out_.publish();
    io::checkpoint c;
    c.meta = meta_;
    save_run(run_.base, c, packing_);
    archive a;
    a.put_integers("exchange.where", {static_cast<std::int64_t>(run_.base.start_index), run_.chain ? 1 : 0,
                                      static_cast<std::int64_t>(run_.diagnostics.size())});
    if (run_.chain) save_chain(*run_.chain, a);
    save_diagnostics(run_.diagnostics, a);
    a.put_integers("output.frames", {out_.frames()});
    a.put("output.path", p_.output);
    put_archive(c, a);
    store_parameters(c, "population", restart_key(p_, sum_.t_dyn.value));
    io::write_checkpoint(ckpt_path_, c);
    control_.checkpoint_written(sweeps_done());
  }

  exchange_run& run_;
  run_output& out_;
  const io::loaded_packing& packing_;
  const population_parameters& p_;
  const io::run_metadata& meta_;
  const population_summary& sum_;
  std::string ckpt_path_;
  std::vector<double> temps_;
  run_control control_;
  bool stopped_ = false;
};

population_summary finish_exchange(exchange_run& run, run_output& out, const population_parameters& p,
                                   const io::run_metadata& meta, population_summary sum, bool done, double seconds) {
  sum.exchange = run.diagnostics;
  if (run.chain) {  // stopped: the chain under way, as far as it got
    sum.exchange.push_back(diagnose_chain(*run.chain, run.base.starts[run.base.start_index], p));
    run.base.replica_steps += run.chain->setup->fire_steps;
  }
  return finish_run(run.base, out, p, meta, std::move(sum), done, seconds);
}

}  // namespace

population_summary run_exchange(const io::loaded_packing& start, population_summary sum, const population_parameters& p,
                                const io::run_metadata& meta) {
  exchange_run run;
  run.base.starts = make_starts(p);
  run.base.endpoints = make_endpoints(p, sum.t_dyn.value);
  run_output out(p.output, meta);
  exchange_machine m(run, out, start, p, meta, sum);
  const bool done = m.run();
  return finish_exchange(run, out, p, meta, std::move(sum), done, m.elapsed_seconds());
}

population_summary resume_exchange(const io::checkpoint& c, const std::string& checkpoint, population_summary sum,
                                   const population_parameters& p, const io::run_metadata& meta) {
  const archive a = archive_of(c);
  const auto restarted = restart_output_of(c, a, checkpoint, p.output, meta.command_line);
  exchange_run run;
  run.base.starts = make_starts(p);
  run.base.endpoints = make_endpoints(p, sum.t_dyn.value);
  restore_run(run.base, c, p);
  const auto where = a.get_integers("exchange.where");
  if (where.size() != 3 || where[0] < 0 || static_cast<std::size_t>(where[0]) > run.base.starts.size() || where[2] < 0)
    throw std::invalid_argument("checkpoint: 'exchange.where' is not a position of the replica-exchange sampler");
  run.base.start_index = static_cast<std::size_t>(where[0]);
  run.diagnostics = restore_diagnostics(a, static_cast<std::size_t>(where[2]));
  io::loaded_packing grains;
  grains.state = c.state;
  grains.box = c.box;
  if (where[1])
    run.chain = restore_chain(a, p, grains, temperatures_of(run.base.endpoints), run.base.start_index,
                              run.base.starts.at(run.base.start_index));
  run_output out(p.output, restarted.meta, restarted.frames, restarted.source);
  spdlog::info("population: restarting the replica exchange from {} (start {}, sweep {})", checkpoint,
               run.base.start_index, run.chain ? run.chain->rx->sweeps() : 0);
  exchange_machine m(run, out, grains, p, restarted.meta, sum);
  const bool done = m.run();
  return finish_exchange(run, out, p, restarted.meta, std::move(sum), done, m.elapsed_seconds());
}

}  // namespace edwards::population_detail
