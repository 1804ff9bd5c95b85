#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "edwards/analysis/annealing_scheduler.hpp"
#include "edwards/core/parallel.hpp"

namespace edwards {

// Population annealing (Hukushima & Iba 2003; Machta 2010) along the stages of the annealing
// scheduler, for any schedulable dynamics that can be reseeded.
//
// A population of R replicas moves through a sequence of *levels* (parameter points). At each
// level after the first, every replica's weight is multiplied by p_new(x) / p_old(x), the ratio
// of the unnormalised densities of the two levels at its configuration (for Boltzmann weights
// exp(-beta* E - beta_aux E_block): exp(-(Delta beta*) E - (Delta beta_aux) E_block)). When the
// effective size of the weighted population falls below resample_below x R, it is resampled
// (systematic resampling: R copies, replica r copied about R w_r / sum w times) and the weights
// are reset to 1. Resampling at every level, even with nearly equal weights, would lose a few
// families each time: over hundreds of levels that drift alone leaves one family. Every replica
// is given new noise at every level (so copies part), and all relax for `steps_per_level` steps
// at the new level. The weighted mean of the ratio estimates the ratio of partition functions,
// so ln Z(level) - ln Z(first level) accumulates along the way. resample_now() equalises the
// weights on request (before a measurement that wants an unweighted population).
//
// Levels come from the stages: a stage of duration L steps holds levels at its clock points
// k = 0, s, 2s, ... < L (s = steps_per_level), each level's parameters being the stage's
// schedules evaluated there (the same clock rules as annealing_scheduler::apply), and each level
// runs min(s, L - k) steps. A stage's end point is the next stage's first level: end a run with
// a constant stage (a hold) to relax and measure at the final point.
//
// Diagnostics per level (population_level): the effective size of the reweighted population
// (sum w)^2 / sum w^2 before resampling (R: the levels overlap perfectly; 1: one replica carries
// all the weight, the schedule is too fast for the population), the number of distinct families
// (descendants of one initial replica) after resampling, and ln Z.
//
// Determinism. Replicas step in parallel (parallel_for), each writing only its own slot; weights
// are computed per replica and reduced in replica order; the resampling draws its uniform from
// a counter-based generator keyed by (seed, level index). Results are therefore identical
// whatever the thread count. Copies get seeds mixed from (seed, level index, replica index), so
// no two replicas share noise after a resampling.
//
// Stopping and restart. set_stop(predicate) is asked after every level; run() returns false at a
// level boundary with position() telling where. Everything the continuation needs is the
// replicas, their families, ln Z, the level records and the position: a population rebuilt from
// those (restore()) continues bit for bit, because nothing else carries state between levels.
template <class D>
concept population_member = schedulable<D> && requires(D& d, std::uint64_t seed) { d.reseed(seed); };

// A level: parameter name -> value, in name order.
using parameter_point = std::map<std::string, double, std::less<>>;

struct population_options {
  std::size_t replicas = 64;            // R >= 2
  std::uint64_t steps_per_level = 1000; // s >= 1
  std::uint64_t seed = 1;               // resampling and replica noise
  double resample_below = 0.5;          // resample when the effective size < this x R; (0, 1]
  unsigned threads = 0;                 // 0: thread_count()
  void validate() const;
};

struct population_level {
  std::uint64_t stage = 0, level = 0;   // level index inside the stage
  std::uint64_t index = 0;              // level index over the whole run (0 = first level)
  parameter_point point;
  double ln_z = 0.0;                    // ln Z(point) - ln Z(first level)
  double effective_size = 0.0;          // of the weighted population entering this level (R at the first)
  std::size_t families = 0;             // distinct families after any resampling
};

// Where a run stands: the next level to enter (stage, level inside it). A finished run has stage
// == number of stages, level == 0.
struct population_position {
  std::uint64_t stage = 0, level = 0;
  bool operator==(const population_position&) const = default;
};

namespace population {
// ln(mean exp(log_w)), computed stably (log-sum-exp).
[[nodiscard]] double log_mean_exp(std::span<const double> log_w);
// (sum w)^2 / sum w^2 for w = exp(log_w).
[[nodiscard]] double effective_size(std::span<const double> log_w);
// Systematic resampling: R ancestor indices in increasing order, index r appearing
// floor or ceil of R w_r / sum w times; u in (0, 1) is the single uniform draw.
[[nodiscard]] std::vector<std::size_t> systematic_resample(std::span<const double> log_w, double u);
// Number of distinct values.
[[nodiscard]] std::size_t distinct(std::vector<std::uint64_t> ids);
// A seed for replica r at level index k, well mixed from the run's seed (splitmix64), < 2^53.
[[nodiscard]] std::uint64_t replica_seed(std::uint64_t seed, std::uint64_t level_index, std::uint64_t replica);
// The uniform of the resampling at level index k.
[[nodiscard]] double resampling_uniform(std::uint64_t seed, std::uint64_t level_index);
// Number of levels of a stage: ceil(duration / steps_per_level).
[[nodiscard]] std::uint64_t level_count(std::uint64_t duration, std::uint64_t steps_per_level);
}  // namespace population

template <population_member D>
class population_annealer {
 public:
  // log of the unnormalised density of a configuration at a level.
  using log_density_fn = std::function<double(const D&, const parameter_point&)>;
  // Called after the replicas relaxed at a level (the level's record is the last of levels()). It
  // may call resample_now() to measure an equally weighted population.
  using observer_fn = std::function<void(population_annealer&, const population_level&)>;

  population_annealer(std::vector<D> replicas, log_density_fn log_density, population_options options)
      : replicas_(std::move(replicas)), log_density_(std::move(log_density)), options_(options) {
    options_.validate();
    if (replicas_.size() != options_.replicas)
      throw std::invalid_argument("population_annealer: " + std::to_string(replicas_.size()) +
                                  " replicas given, options.replicas = " + std::to_string(options_.replicas));
    families_.resize(replicas_.size());
    for (std::size_t r = 0; r < families_.size(); ++r) families_[r] = r;
    log_weights_.assign(replicas_.size(), 0.0);
  }

  // A run saved at a level boundary: its replicas, families, ln Z, level records and position.
  static population_annealer restore(std::vector<D> replicas, std::vector<std::uint64_t> families,
                                     std::vector<double> log_weights, std::vector<population_level> levels,
                                     population_position at, log_density_fn log_density, population_options options) {
    population_annealer a(std::move(replicas), std::move(log_density), options);
    if (families.size() != a.replicas_.size() || log_weights.size() != a.replicas_.size())
      throw std::invalid_argument("population_annealer::restore: " + std::to_string(families.size()) + " families and " +
                                  std::to_string(log_weights.size()) + " weights for " +
                                  std::to_string(a.replicas_.size()) + " replicas");
    a.families_ = std::move(families);
    a.log_weights_ = std::move(log_weights);
    a.levels_ = std::move(levels);
    a.position_ = at;
    return a;
  }

  void set_stop(std::function<bool(const population_position&)> stop) { stop_ = std::move(stop); }
  void set_observer(observer_fn observer) { observer_ = std::move(observer); }

  // Runs the stages from position(); true when every level is done, false when stopped (at a
  // level boundary).
  bool run(const std::vector<stage<D>>& stages) {
    check(stages);
    for (auto s = position_.stage; s < stages.size(); ++s) {
      const stage<D>& st = stages[s];
      const auto n = population::level_count(st.duration, options_.steps_per_level);
      for (auto j = s == position_.stage ? position_.level : 0; j < n; ++j) {
        const std::uint64_t k = j * options_.steps_per_level;
        enter_level(level_point(st, k), s, j);
        relax(std::min(options_.steps_per_level, st.duration - k));
        if (observer_) observer_(*this, levels_.back());
        position_ = j + 1 < n ? population_position{s, j + 1} : population_position{s + 1, 0};
        if (stop_ && position_.stage < stages.size() && stop_(position_)) return false;
      }
    }
    position_ = {stages.size(), 0};
    return true;
  }

  [[nodiscard]] const std::vector<D>& replicas() const { return replicas_; }
  std::vector<D>& replicas() { return replicas_; }
  [[nodiscard]] const std::vector<std::uint64_t>& families() const { return families_; }
  // ln of each replica's weight (0 after a resampling): measure with these, or resample_now().
  [[nodiscard]] const std::vector<double>& log_weights() const { return log_weights_; }
  // Resamples now by the current weights (a no-op when they are all equal), keyed by the last
  // level's index on a stream of its own: a restart that repeats the call repeats the draw.
  void resample_now() {
    if (std::all_of(log_weights_.begin(), log_weights_.end(), [&](double w) { return w == log_weights_.front(); })) return;
    resample(log_weights_, population::resampling_uniform(options_.seed ^ 0x6d65617375726520ULL, levels_.size()));
    if (!levels_.empty()) levels_.back().families = population::distinct(families_);
  }
  [[nodiscard]] const std::vector<population_level>& levels() const { return levels_; }
  [[nodiscard]] const population_position& position() const { return position_; }
  [[nodiscard]] const population_options& options() const { return options_; }
  [[nodiscard]] double ln_z() const { return levels_.empty() ? 0.0 : levels_.back().ln_z; }

  // The parameters of the level at clock point k of a stage (annealing_scheduler's clock rules).
  static parameter_point level_point(const stage<D>& st, std::uint64_t k) {
    parameter_point p;
    double t = static_cast<double>(k);
    if (st.clock == schedule_clock::local_fraction) t /= static_cast<double>(st.duration);
    else if (st.clock != schedule_clock::local_step)
      throw std::invalid_argument("population_annealer: stage '" + st.name +
                                  "' uses a global clock; accepted: local_step, local_fraction");
    for (const auto& [name, sched] : st.parameters) p.emplace(name, sched.value(t));
    return p;
  }

 private:
  void check(const std::vector<stage<D>>& stages) const {
    if (position_.stage > stages.size())
      throw std::invalid_argument("population_annealer: position.stage = " + std::to_string(position_.stage) +
                                  ", accepted: <= " + std::to_string(stages.size()));
    for (const auto& st : stages) {
      if (st.duration == 0)
        throw std::invalid_argument("population_annealer: stage '" + st.name + "' has duration 0; accepted: >= 1");
      for (const auto& [name, sched] : st.parameters)
        if (sched.empty())
          throw std::invalid_argument("population_annealer: stage '" + st.name + "' parameter '" + name +
                                      "' has an empty schedule");
    }
  }

  // Reweights from the previous level into `point`, resamples, reseeds and sets the parameters.
  void enter_level(const parameter_point& point, std::uint64_t stage_index, std::uint64_t level) {
    const std::size_t n = replicas_.size();
    population_level rec;
    rec.stage = stage_index;
    rec.level = level;
    rec.index = levels_.size();
    rec.point = point;
    rec.effective_size = static_cast<double>(n);
    if (!levels_.empty()) {
      const parameter_point& previous = levels_.back().point;
      std::vector<double> log_w(n);
      parallel_for(n, threads(), [&](std::size_t r) {
        log_w[r] = log_weights_[r] + log_density_(replicas_[r], point) - log_density_(replicas_[r], previous);
      });
      for (double w : log_w)
        if (!std::isfinite(w))
          throw std::invalid_argument("population_annealer: a non-finite log weight entering level " +
                                      std::to_string(rec.index) + " of stage " + std::to_string(stage_index));
      // Z_new / Z_old = sum W w / sum W, W the weights carried in.
      rec.ln_z = levels_.back().ln_z + population::log_mean_exp(log_w) - population::log_mean_exp(log_weights_);
      rec.effective_size = population::effective_size(log_w);
      if (rec.effective_size < options_.resample_below * static_cast<double>(n)) {
        resample(log_w, population::resampling_uniform(options_.seed, rec.index));
      } else {
        log_weights_ = std::move(log_w);
      }
    }
    for (std::size_t r = 0; r < n; ++r) {
      replicas_[r].reseed(population::replica_seed(options_.seed, rec.index, r));
      for (const auto& [name, value] : point) replicas_[r].set_parameter(name, value);
    }
    rec.families = population::distinct(families_);
    levels_.push_back(std::move(rec));
  }

  void resample(const std::vector<double>& log_w, double u) {
    const auto parents = population::systematic_resample(log_w, u);
    std::vector<D> next;
    next.reserve(replicas_.size());
    std::vector<std::uint64_t> next_families(replicas_.size());
    for (std::size_t r = 0; r < parents.size(); ++r) {
      next.push_back(replicas_[parents[r]]);
      next_families[r] = families_[parents[r]];
    }
    replicas_ = std::move(next);
    families_ = std::move(next_families);
    std::fill(log_weights_.begin(), log_weights_.end(), 0.0);
  }

  void relax(std::uint64_t steps) {
    parallel_for(replicas_.size(), threads(), [&](std::size_t r) {
      for (std::uint64_t k = 0; k < steps; ++k) replicas_[r].step();
    });
  }

  [[nodiscard]] unsigned threads() const { return options_.threads > 0 ? options_.threads : thread_count(); }

  std::vector<D> replicas_;
  std::vector<std::uint64_t> families_;
  std::vector<double> log_weights_;
  log_density_fn log_density_;
  population_options options_;
  std::vector<population_level> levels_;
  population_position position_;
  std::function<bool(const population_position&)> stop_;
  observer_fn observer_;
};

}  // namespace edwards
