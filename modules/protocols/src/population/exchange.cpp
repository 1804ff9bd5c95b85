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
#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include "exchange_chain.hpp"
#include "edwards/protocols/run_output.hpp"

namespace edwards::population_detail {

namespace {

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
        const auto before = counts_of(ch);
        ch.rx->sweep();
        if (static_cast<double>(ch.rx->sweeps()) > burn) measure_sweep(ch, p_);
        else if (adapts_step(ch.setup->move)) adapt_steps(ch, before);
        const auto done = sweeps_done();
        control_.report_now(done, std::nan(""));  // sweeps, no strain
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
    o.label = "population (replica exchange)";
    o.unit = "sweep";
    return o;
  }
  [[nodiscard]] std::uint64_t sweeps_done() const {
    return run_.base.start_index * p_.exchange_sweeps + (run_.chain ? run_.chain->rx->sweeps() : 0);
  }
  [[nodiscard]] const std::string& start_name() const { return run_.base.starts[run_.base.start_index]; }

  // What a sweep's adaptation compares: per level, the moves tried and accepted, and the trials
  // refused within the overlap cap before FIRE (`grains` moves).
  struct level_counts {
    std::vector<exchange_counts> moves;
    std::vector<std::uint64_t> capped;
  };
  static level_counts counts_of(const chain_run& ch) {
    level_counts c{ch.rx->record().moves, {}};
    for (const auto& n : ch.setup->capped) c.capped.push_back(n.load());
    return c;
  }

  // During the burn-in only (measured sweeps keep everything fixed: detailed balance). Each level's
  // step grows by 20 % when more than half of its moves in the sweep were accepted and shrinks by
  // 20 % when fewer than a fifth were, within [1e-4, max_step] smaller radii (exchange_chain.hpp).
  // `grains` moves count only the trials that reached FIRE (a trial refused within the cap cost
  // nothing), and once the step is at its largest and still more than half are accepted the
  // energy does not hold x0 there: the level's single-grain moves per trial double (up to
  // max_grain_moves), and halve again before the step shrinks.
  void adapt_steps(chain_run& ch, const level_counts& before) {
    const double r = packing_.state.radius.minCoeff();
    const auto now = counts_of(ch);
    const bool runs = ch.setup->move == move_kind::grains;  // trials of many single-grain moves
    for (std::size_t k = 0; k < now.moves.size(); ++k) {
      const auto capped = runs ? now.capped[k] - before.capped[k] : 0;
      const double tried = static_cast<double>(now.moves[k].attempted - before.moves[k].attempted - capped);
      const double rate = tried > 0 ? static_cast<double>(now.moves[k].accepted - before.moves[k].accepted) / tried : 0.0;
      double& step = ch.setup->step[k];
      auto& moves = ch.setup->grain_moves[k];
      const double largest = max_step(ch.setup->move) * r;
      if (!runs) {
        if (rate > 0.5) step *= 1.2;
        if (rate < 0.2) step /= 1.2;
      } else if (tried == 0) {
        if (capped > 0) step /= 1.2;  // every trial refused within the cap: the step is too large for it
      } else if (rate > 0.5) {
        if (step < largest) step *= 1.2;
        else moves = std::min(2 * moves, max_grain_moves(packing_.state.n()));
      } else if (rate < 0.2) {
        if (moves > 1) moves /= 2;
        else step /= 1.2;
      }
      step = std::clamp(step, 1e-4 * r, largest);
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
