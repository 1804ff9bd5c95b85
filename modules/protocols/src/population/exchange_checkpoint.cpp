// The replica-exchange sampler in a checkpoint: every member's x0 (J is mapped again by the same
// FIRE on restore, so the chain continues bit for bit), the exchange record, the rows measured
// so far and the finished starts' diagnostics, under "exchange.*".
#include <fmt/core.h>

#include "edwards/core/parallel.hpp"
#include "exchange_chain.hpp"

namespace edwards::population_detail {

namespace {

Eigen::MatrixXd row_of(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::MatrixXd>(v.data(), 1, static_cast<Eigen::Index>(v.size()));
}
std::vector<double> vector_of(const Eigen::MatrixXd& m) { return {m.data(), m.data() + m.size()}; }

}  // namespace

std::uint64_t chain_seed(const population_parameters& p, std::size_t start_index) {
  return population::replica_seed(p.seed, 8000 + start_index, 0);
}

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
                                   static_cast<std::int64_t>(ch.setup->fire_steps.load()),
                                   static_cast<std::int64_t>(ch.setup->refused_far.load()),
                                   static_cast<std::int64_t>(ch.setup->refused_reverse.load())});
  a.put("exchange.step", row_of(ch.setup->step));
  a.put_integers("exchange.grain_moves", std::vector<std::int64_t>(ch.setup->grain_moves.begin(), ch.setup->grain_moves.end()));
  a.put("exchange.initial", ch.initial);
  for (std::size_t k = 0; k < levels; ++k) {
    a.put(fmt::format("exchange.rows.{}", k), ch.rows[k]);
  }
}

chain_run restore_chain(const archive& a, const population_parameters& p, const io::loaded_packing& packing,
                        const std::vector<double>& temps, std::size_t start_index, const std::string& start_name) {
  chain_run ch;
  const std::size_t levels = temps.size(), ladders = p.replicas;
  ch.setup = make_setup(p, packing, start_name, levels);
  ch.setup->step = vector_of(a.matrix("exchange.step", 1, static_cast<Eigen::Index>(levels)));
  if (a.contains("exchange.grain_moves")) {  // checkpoints before `grains` moves existed have ones
    const auto m = a.get_integers("exchange.grain_moves");
    if (m.size() != levels)
      throw std::invalid_argument(fmt::format("checkpoint: exchange.grain_moves has {} levels, the run {}", m.size(), levels));
    ch.setup->grain_moves.assign(m.begin(), m.end());
  }
  std::vector<std::vector<blocked_member>> l(ladders, std::vector<blocked_member>(levels));
  parallel_for_uneven(ladders * levels, [&](std::size_t i) {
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
      trav.size() != ladders || work.size() != 8)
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
  ch.setup->refused_far = static_cast<std::uint64_t>(work[6]);
  ch.setup->refused_reverse = static_cast<std::uint64_t>(work[7]);
  ch.rx.emplace(temps, std::move(l), chain_seed(p, start_index), std::move(rec));
  ch.initial = a.matrix("exchange.initial", static_cast<Eigen::Index>(ladders), population_columns);
  for (std::size_t k = 0; k < levels; ++k) {
    ch.rows.push_back(a.matrix(fmt::format("exchange.rows.{}", k), -1, population_columns));
  }
  return ch;
}

// Diagnostics of the finished starts: [t_star, move, new state, swap, first half +- , second half +-, z]
// per level, and the start's counts.
void save_diagnostics(const std::vector<exchange_start_diagnostics>& ds, archive& a) {
  for (std::size_t s = 0; s < ds.size(); ++s) {
    const auto& d = ds[s];
    Eigen::MatrixXd m(static_cast<Eigen::Index>(d.levels.size()), 11);
    for (std::size_t k = 0; k < d.levels.size(); ++k) {
      const auto& lv = d.levels[k];
      m.row(static_cast<Eigen::Index>(k)) << lv.t_star, lv.move_acceptance, lv.new_state_fraction, lv.swap_acceptance,
          lv.first_half.value, lv.first_half.error, lv.second_half.value, lv.second_half.error, lv.stationarity_z, lv.step,
          static_cast<double>(lv.grain_moves);
    }
    a.put(fmt::format("exchange.diagnostics.{}", s), std::move(m));
    a.put(fmt::format("exchange.diagnostics.{}.start", s), d.start);
    a.put_integers(fmt::format("exchange.diagnostics.{}.counts", s),
                   {static_cast<std::int64_t>(d.sweeps), static_cast<std::int64_t>(d.trials),
                    static_cast<std::int64_t>(d.refused_overlap), static_cast<std::int64_t>(d.refused_fire),
                    static_cast<std::int64_t>(d.refused_unjammed), static_cast<std::int64_t>(d.fire_steps),
                    static_cast<std::int64_t>(d.traversals), static_cast<std::int64_t>(d.refused_far),
                    static_cast<std::int64_t>(d.refused_reverse)});
  }
}

std::vector<exchange_start_diagnostics> restore_diagnostics(const archive& a, std::size_t starts) {
  std::vector<exchange_start_diagnostics> ds;
  for (std::size_t s = 0; s < starts; ++s) {
    exchange_start_diagnostics d;
    d.start = a.string(fmt::format("exchange.diagnostics.{}.start", s));
    const auto c = a.get_integers(fmt::format("exchange.diagnostics.{}.counts", s));
    if (c.size() != 9) throw std::invalid_argument("checkpoint: exchange diagnostics of another shape");
    d.sweeps = static_cast<std::uint64_t>(c[0]), d.trials = static_cast<std::uint64_t>(c[1]);
    d.refused_overlap = static_cast<std::uint64_t>(c[2]), d.refused_fire = static_cast<std::uint64_t>(c[3]);
    d.refused_unjammed = static_cast<std::uint64_t>(c[4]), d.fire_steps = static_cast<std::uint64_t>(c[5]);
    d.traversals = static_cast<std::uint64_t>(c[6]), d.refused_far = static_cast<std::uint64_t>(c[7]);
    d.refused_reverse = static_cast<std::uint64_t>(c[8]);
    const auto& m = a.matrix(fmt::format("exchange.diagnostics.{}", s));
    if (m.cols() != 10 && m.cols() != 11)  // 10: before `grains` moves, one single-grain move per trial
      throw std::invalid_argument("checkpoint: exchange diagnostics of another shape");
    for (Eigen::Index k = 0; k < m.rows(); ++k)
      d.levels.push_back({m(k, 0), m(k, 9), m(k, 1), m(k, 2), m(k, 3), {m(k, 4), m(k, 5)}, {m(k, 6), m(k, 7)}, m(k, 8),
                          m.cols() == 11 ? static_cast<std::uint64_t>(m(k, 10)) : 1});
    ds.push_back(std::move(d));
  }
  return ds;
}

}  // namespace edwards::population_detail
