#pragma once
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "edwards/core/parallel.hpp"
#include "edwards/core/rng.hpp"

namespace edwards {

// Replica exchange (parallel tempering; Swendsen & Wang 1986, Hukushima & Nemoto 1996) over a
// ladder of temperatures, for any member that can propose a symmetric move and tell its energy.
//
// Each ladder holds one member per level, levels in increasing temperature. A sweep is
//   1. a Metropolis move of every member of every ladder: trial = m.propose(seed, k), accepted with
//      probability min(1, exp(-(E_trial - E) / T_k)); a trial with a non-finite energy (a failed
//      map, a refused configuration) is rejected;
//   2. swaps of neighbouring levels in every ladder, pairs (0,1), (2,3), ... on even sweeps and
//      (1,2), (3,4), ... on odd ones, each accepted with min(1, exp((1/T_k - 1/T_k+1)(E_k - E_k+1))).
// The level k is the move's (a member may size its step by it: small steps where T is low, large
// where it is high; a step that changes while measuring breaks detailed balance, so adapt it
// during a burn-in only). If propose() draws the trial from a density symmetric in (current,
// trial) over some space of
// configurations x and energy() is a function E(x), every level samples exp(-E(x) / T_k) over that
// space exactly (detailed balance), with any T-independent prior: the swaps are exact for it
// too, because each configuration carries its own prior. Ladders are independent chains (no
// exchange between ladders): their spread is the error bar, and ladders from different starts
// are the test that the chain forgot its start.
//
// A member may also carry a prior that does not depend on T: log_prior(), a log weight of its
// configuration. The move is then accepted with min(1, exp(-(E_trial - E) / T_k + log_prior_trial
// - log_prior)), so every level samples prior(x) exp(-E(x) / T_k); the swaps are unchanged (the
// prior travels with the configuration). Members without log_prior() have a flat prior.
//
// Determinism. Every uniform and every trial's seed is a pure function of (seed, sweep, ladder,
// level) (counter_rng), moves run in parallel over all members (parallel_for_uneven, since
// members' trials may cost very differently; each writes its own slot) and swaps run in order:
// results are identical whatever the thread count, and a run restored from its members, walkers,
// counters and sweep count continues bit for bit.
//
// Diagnostics: per level the move acceptance, per neighbouring pair the swap acceptance, and per
// ladder the walkers' traversals (a walker, identified by the level it started at, counts one
// each time it reaches the end of the ladder opposite to the last end it touched): a ladder with
// no traversals has not mixed across temperatures.
template <class M>
concept exchange_member = std::copy_constructible<M> && requires(const M& m, std::uint64_t seed, std::size_t level) {
  { m.energy() } -> std::convertible_to<double>;
  { m.propose(seed, level) } -> std::same_as<M>;
};

// The member's T-independent log prior, 0 for members without one.
template <exchange_member M>
[[nodiscard]] double log_prior_of(const M& m) {
  if constexpr (requires { { m.log_prior() } -> std::convertible_to<double>; })
    return static_cast<double>(m.log_prior());
  else
    return 0.0;
}

struct exchange_counts {
  std::uint64_t attempted = 0, accepted = 0;
  [[nodiscard]] double rate() const {
    return attempted > 0 ? static_cast<double>(accepted) / static_cast<double>(attempted) : 0.0;
  }
  bool operator==(const exchange_counts&) const = default;
};

// Where a run stands: what a checkpoint needs beside the members themselves.
struct exchange_record {
  std::uint64_t sweeps = 0;
  std::vector<std::vector<std::uint64_t>> walker;  // [ladder][level]: id of the walker there
  std::vector<std::vector<int>> last_end;          // [ladder][walker]: -1 bottom, +1 top, 0 neither yet
  std::vector<std::uint64_t> traversals;           // per ladder
  std::vector<exchange_counts> moves;              // per level, summed over ladders
  std::vector<exchange_counts> swaps;              // per pair (k, k+1), summed over ladders
  bool operator==(const exchange_record&) const = default;
};

namespace exchange {
// The seed of a trial and the uniforms of the sweep (splitmix64-mixed from the run's seed).
[[nodiscard]] inline std::uint64_t trial_seed(std::uint64_t seed, std::uint64_t sweep, std::uint64_t ladder,
                                              std::uint64_t level) {
  return splitmix64(splitmix64(splitmix64(seed ^ 0x7265706c69636165ULL) + sweep) + (ladder << 20 | level)) >> 11;  // < 2^53
}
// Metropolis: accept when u < exp(log_ratio); a NaN log ratio is rejected.
[[nodiscard]] inline bool accept(double log_ratio, double u) { return log_ratio >= 0.0 || u < std::exp(log_ratio); }
}  // namespace exchange

template <exchange_member M>
class replica_exchange {
 public:
  // ladders[l][k]: the member at level k of ladder l; temperatures increasing and positive.
  replica_exchange(std::vector<double> temperatures, std::vector<std::vector<M>> ladders, std::uint64_t seed,
                   unsigned threads = 0)
      : t_(std::move(temperatures)), ladders_(std::move(ladders)), seed_(seed), threads_(threads) {
    if (t_.size() < 2) throw std::invalid_argument("replica_exchange: " + std::to_string(t_.size()) + " levels; accepted: >= 2");
    for (std::size_t k = 0; k < t_.size(); ++k)
      if (!(t_[k] > 0.0) || !std::isfinite(t_[k]) || (k > 0 && !(t_[k] > t_[k - 1])))
        throw std::invalid_argument("replica_exchange: temperature[" + std::to_string(k) + "] = " + std::to_string(t_[k]) +
                                    "; accepted: finite, positive, increasing");
    if (ladders_.empty()) throw std::invalid_argument("replica_exchange: no ladders; accepted: >= 1");
    for (const auto& l : ladders_)
      if (l.size() != t_.size())
        throw std::invalid_argument("replica_exchange: a ladder of " + std::to_string(l.size()) + " members for " +
                                    std::to_string(t_.size()) + " levels");
    rec_.walker.assign(ladders_.size(), std::vector<std::uint64_t>(t_.size()));
    for (auto& w : rec_.walker)
      for (std::size_t k = 0; k < w.size(); ++k) w[k] = k;
    rec_.last_end.assign(ladders_.size(), std::vector<int>(t_.size(), 0));
    rec_.traversals.assign(ladders_.size(), 0);
    rec_.moves.assign(t_.size(), {});
    rec_.swaps.assign(t_.size() - 1, {});
    for (std::size_t l = 0; l < ladders_.size(); ++l) touch_ends(l);
  }

  // A run saved between sweeps (record() and the members then).
  replica_exchange(std::vector<double> temperatures, std::vector<std::vector<M>> ladders, std::uint64_t seed,
                   exchange_record record, unsigned threads = 0)
      : replica_exchange(std::move(temperatures), std::move(ladders), seed, threads) {
    const auto ok = [&](std::size_t a, std::size_t b) { return a == b; };
    if (!ok(record.walker.size(), ladders_.size()) || !ok(record.last_end.size(), ladders_.size()) ||
        !ok(record.traversals.size(), ladders_.size()) || !ok(record.moves.size(), t_.size()) ||
        !ok(record.swaps.size(), t_.size() - 1))
      throw std::invalid_argument("replica_exchange: a saved record of another shape than the ladders");
    rec_ = std::move(record);
  }

  void sweep() {
    const std::size_t levels = t_.size(), n = ladders_.size() * levels;
    std::vector<int> took(n, 0);
    const unsigned threads = threads_ > 0 ? threads_ : thread_count();
    parallel_for_uneven(n, threads, [&](std::size_t i) {
      const std::size_t l = i / levels, k = i % levels;
      M& m = ladders_[l][k];
      M trial = m.propose(exchange::trial_seed(seed_, rec_.sweeps, l, k), k);
      const double de = static_cast<double>(trial.energy()) - static_cast<double>(m.energy());
      const double u = uniform(l, k, 0);
      const double log_ratio = -de / t_[k] + (log_prior_of(trial) - log_prior_of(m));
      if (std::isfinite(static_cast<double>(trial.energy())) && exchange::accept(log_ratio, u)) {
        m = std::move(trial);
        took[i] = 1;
      }
    });
    for (std::size_t i = 0; i < n; ++i) {
      ++rec_.moves[i % levels].attempted;
      rec_.moves[i % levels].accepted += static_cast<std::uint64_t>(took[i]);
    }
    for (std::size_t l = 0; l < ladders_.size(); ++l) {
      for (std::size_t k = rec_.sweeps % 2; k + 1 < levels; k += 2) {
        auto& a = ladders_[l][k];
        auto& b = ladders_[l][k + 1];
        const double log_ratio = (1.0 / t_[k] - 1.0 / t_[k + 1]) *
                                 (static_cast<double>(a.energy()) - static_cast<double>(b.energy()));
        ++rec_.swaps[k].attempted;
        if (exchange::accept(log_ratio, uniform(l, k, 1))) {
          std::swap(a, b);
          std::swap(rec_.walker[l][k], rec_.walker[l][k + 1]);
          ++rec_.swaps[k].accepted;
        }
      }
      touch_ends(l);
    }
    ++rec_.sweeps;
  }

  [[nodiscard]] const std::vector<double>& temperatures() const { return t_; }
  [[nodiscard]] const std::vector<std::vector<M>>& ladders() const { return ladders_; }
  [[nodiscard]] const M& member(std::size_t ladder, std::size_t level) const { return ladders_[ladder][level]; }
  [[nodiscard]] const exchange_record& record() const { return rec_; }
  [[nodiscard]] std::uint64_t sweeps() const { return rec_.sweeps; }

 private:
  [[nodiscard]] double uniform(std::size_t ladder, std::size_t level, std::uint64_t what) const {
    const counter_rng rng(seed_ ^ 0x65786368616e6765ULL);
    return rng.uniform4(rec_.sweeps, ladder * t_.size() + level, 2 * 0x100 + what).u[0];
  }

  // The walkers now at the two ends: one traversal each time a walker reaches the end opposite
  // to the one it touched last.
  void touch_ends(std::size_t l) {
    const std::size_t top = t_.size() - 1;
    for (const auto& [k, end] : {std::pair{std::size_t{0}, -1}, std::pair{top, +1}}) {
      int& last = rec_.last_end[l][rec_.walker[l][k]];
      if (last == -end) ++rec_.traversals[l];
      last = end;
    }
  }

  std::vector<double> t_;
  std::vector<std::vector<M>> ladders_;
  std::uint64_t seed_;
  unsigned threads_;
  exchange_record rec_;
};

}  // namespace edwards
