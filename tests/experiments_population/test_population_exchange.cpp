// The replica exchange over blocked states of `edwards population`, scaled down on the packing of
// test_population_experiment.cpp (population_fixture.hpp): its ladders and record, its moves (walk,
// confined, ball, single grains, runs of them) and the stress field, each identical on 1 and 2
// threads and continued bit for bit after a stop.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "population_fixture.hpp"

using namespace edwards;
using namespace edwards::population_test;

namespace {

population_parameters exchange_protocol(const fixture& f, const std::string& name) {
  auto p = f.params(name);
  p.paper_paths = false;
  p.curve_points = 4;
  p.replicas = 3;
  p.exchange_sweeps = 12;
  p.exchange_burn_in = 0.5;
  p.exchange_step = 0.01;
  return p;
}

void check_same_exchange(const population_summary& a, const population_summary& b) {
  check_same(a, b);
  REQUIRE(a.exchange.size() == b.exchange.size());
  for (std::size_t s = 0; s < a.exchange.size(); ++s) {
    CHECK(a.exchange[s].trials == b.exchange[s].trials);
    CHECK(a.exchange[s].fire_steps == b.exchange[s].fire_steps);
    CHECK(a.exchange[s].traversals == b.exchange[s].traversals);
    CHECK(a.exchange[s].refused_far == b.exchange[s].refused_far);
    CHECK(a.exchange[s].refused_reverse == b.exchange[s].refused_reverse);
    for (std::size_t k = 0; k < a.exchange[s].levels.size(); ++k) {
      CHECK(same_bits(a.exchange[s].levels[k].move_acceptance, b.exchange[s].levels[k].move_acceptance));
      CHECK(same_bits(a.exchange[s].levels[k].step, b.exchange[s].levels[k].step));
      CHECK(a.exchange[s].levels[k].grain_moves == b.exchange[s].levels[k].grain_moves);
    }
  }
}

// The run `one` (one thread) again on two threads, and stopped after 9 sweeps and continued: all
// three the same bit for bit.
template <class Make>
void check_threads_and_restart(const fixture& f, const std::string& tag, const Make& make, const population_summary& one) {
  set_thread_count(2);
  const auto two = f.run(make(tag + "2.h5"));
  check_same_exchange(one, two);
  check_same_exchange(two, f.stopped_and_resumed(make(tag + "part.h5"), 9));
}

// The run `make(name)` on one thread, both starts, every trial of 12 sweeps of 3 ladders x 4
// levels counted (3 first members + 144).
template <class Make>
std::pair<population_parameters, population_summary> one_thread_exchange(const fixture& f, const Make& make,
                                                                         const std::string& name) {
  auto p = make(name);
  set_thread_count(1);
  auto one = f.run(p);
  REQUIRE(one.exchange.size() == 2);
  for (const auto& d : one.exchange) CHECK(d.trials == 3 + 12 * 12);
  return {p, one};
}

}  // namespace

TEST_CASE("Replica exchange over blocked states: ladders per start, every row blocked, the record of the chain") {
  const auto& f = shared();
  set_thread_count(2);
  const auto p = exchange_protocol(f, "exchange.h5");
  const auto s = f.run(p);
  REQUIRE(s.starts.size() == 2);
  REQUIRE(s.exchange.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& r = s.starts[k];
    INFO(r.start);
    CHECK(r.finished);
    // The ladders' starting blocked states, then the four levels.
    REQUIRE(r.points.size() == 5);
    CHECK(r.points[0].name == r.start + "_quench");
    CHECK(r.points[0].samples.rows() == 3);
    for (std::size_t q = 1; q < 5; ++q) {
      const auto& pt = r.points[q];
      INFO(pt.name);
      // Measured at the 6 sweeps after the burn-in, one row per ladder; errors over the ladders.
      CHECK(pt.samples.rows() == 18);
      CHECK(pt.families == 3);
      CHECK(pt.blocked_fraction == 1.0);
      CHECK(pt.energy.mean.value > 0.0);
    }
    CHECK(r.checks.size() == 4);
    const auto& d = s.exchange[k];
    CHECK(d.sweeps == 12);
    CHECK(d.trials == 3 + 12 * 12);  // the starting quenches, then one move per member per sweep
    CHECK(d.fire_steps > d.trials);
    REQUIRE(d.levels.size() == 4);
    for (const auto& lv : d.levels) {
      CHECK(lv.move_acceptance >= 0.0);
      CHECK(lv.move_acceptance <= 1.0);
      CHECK(lv.step > 0.0);
    }
    CHECK(std::isnan(d.levels.back().swap_acceptance));
  }
  // The ergodicity table compares the levels, not the two different starting sets.
  for (const auto& c : s.ergodicity) CHECK(c.point.rfind("curve", 0) == 0);
  std::ifstream in(population_summary_path(p.output));
  const auto j = nlohmann::json::parse(in);
  CHECK(j["population"]["sampler"].get<std::string>().find("replica exchange") != std::string::npos);
  CHECK(j["exchange"]["starts"].size() == 2);
  // The same diagnostics in the HDF5 output: one table per start, a row per level.
  const auto levels = io::read_dataset(p.output, "/results/exchange/random/levels");
  CHECK(levels.rows() == 4);
  CHECK(levels.cols() == 11);
  CHECK(levels(0, 0) == doctest::Approx(s.exchange[0].levels[0].t_star));
  CHECK(levels(3, 2) == doctest::Approx(s.exchange[0].levels[3].move_acceptance));
  CHECK(levels(3, 10) == static_cast<double>(s.exchange[0].levels[3].grain_moves));  // 1: walk moves
  CHECK(j["e_blocked_curve"].size() == 4);
}

TEST_CASE("Replica exchange: identical on 1 and 2 threads, and continued bit for bit after a stop") {
  const auto& f = shared();
  auto p = exchange_protocol(f, "x1.h5");
  set_thread_count(1);
  const auto one = f.run(p);
  p.output = f.dir.file("x2.h5");
  set_thread_count(2);
  const auto two = f.run(p);
  check_same_exchange(one, two);
  // Stops in the random start's burn-in, in its measured sweeps, and in the shear start.
  for (std::uint64_t stop : {4u, 9u, 17u}) {
    INFO("stop after " << stop << " sweeps");
    check_same_exchange(two, f.stopped_and_resumed(exchange_protocol(f, "xpart.h5"), stop));
  }
  auto bad = exchange_protocol(f, "bad.h5");
  bad.paper_paths = true;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("paper_paths = true with exchange_sweeps > 0"), std::invalid_argument);
  bad = exchange_protocol(f, "bad.h5");
  bad.exchange_step = 0.0;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_step = 0"), std::invalid_argument);
}

TEST_CASE("Replica exchange confined near blocked states (exchange_radius): refusals, 1 and 2 threads, restart") {
  const auto& f = shared();
  const auto confined = [&](const std::string& name) {
    auto q = exchange_protocol(f, name);
    q.exchange_radius = 0.05;
    q.exchange_step = 0.05;  // steps beyond the radius: some trials must be refused as far
    return q;
  };
  auto p = confined("c1.h5");
  set_thread_count(1);
  const auto one = f.run(p);
  REQUIRE(one.exchange.size() == 2);
  for (const auto& d : one.exchange) {
    INFO(d.start);
    // Each ladder's first x0 is quenched, then moved onto its blocked state and mapped again.
    CHECK(d.trials == 2 * 3 + 12 * 12);
    CHECK(d.refused_far > 0);
    CHECK(d.refused_far < d.trials);
  }
  for (const auto& r : one.starts)
    for (std::size_t q = 1; q < r.points.size(); ++q) CHECK(r.points[q].blocked_fraction == 1.0);
  const auto j = nlohmann::json::parse(std::ifstream(population_summary_path(p.output)));
  CHECK(j["exchange"]["radius_smaller_radii"] == 0.05);
  CHECK(j["exchange"]["starts"][0]["refused"]["far_from_blocked"] == one.exchange[0].refused_far);
  check_threads_and_restart(f, "c", confined, one);
  auto bad = exchange_protocol(f, "bad.h5");
  bad.exchange_radius = 2.0;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_radius = 2"), std::invalid_argument);
}

TEST_CASE("Replica exchange with ball moves: the chain moves, reverse refusals counted, 1 and 2 threads, restart") {
  const auto& f = shared();
  const auto ball = [&](const std::string& name) {
    auto p = exchange_protocol(f, name);
    p.exchange_radius = 0.2;
    p.exchange_move = "ball";
    return p;
  };
  auto p = ball("b1.h5");
  set_thread_count(1);
  const auto one = f.run(p);
  REQUIRE(one.exchange.size() == 2);
  for (const auto& d : one.exchange) {
    INFO(d.start);
    CHECK(d.trials == 2 * 3 + 12 * 12);
    CHECK(d.refused_far + d.refused_reverse < d.trials);
    // A ball move has no step to adapt: every level keeps the initial one.
    for (const auto& lv : d.levels) CHECK(lv.step == doctest::Approx(p.exchange_step));
    // One trial reaches across the ball: some level accepted moves and changed its blocked state
    // (new states alone could be swaps).
    double moved = 0.0, accepted = 0.0;
    for (const auto& lv : d.levels) moved = std::max(moved, lv.new_state_fraction), accepted += lv.move_acceptance;
    CHECK(moved > 0.0);
    CHECK(accepted > 0.0);
  }
  for (const auto& r : one.starts)
    for (std::size_t q = 1; q < r.points.size(); ++q) CHECK(r.points[q].blocked_fraction == 1.0);
  const auto j = nlohmann::json::parse(std::ifstream(population_summary_path(p.output)));
  CHECK(j["exchange"]["move"] == "ball");
  CHECK(j["exchange"]["starts"][0]["refused"]["no_reverse_move"] == one.exchange[0].refused_reverse);
  check_threads_and_restart(f, "b", ball, one);
  auto bad = ball("bad.h5");
  bad.exchange_radius = 0.0;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_move = ball with exchange_radius = 0"),
                       std::invalid_argument);
  bad = ball("bad.h5");
  bad.exchange_move = "hop";
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_move = 'hop'; accepted: walk, grain, grains, ball"),
                       std::invalid_argument);
}

TEST_CASE("The curve's centre moves every level by the same factor and leaves T_dyn alone") {
  const auto& f = shared();
  auto p = exchange_protocol(f, "centre1.h5");
  p.exchange_sweeps = 2;
  p.start = "random";
  const auto centred = f.run(p);
  p.output = f.dir.file("centre20.h5");
  p.curve_centre = 20.0;
  const auto shifted = f.run(p);
  CHECK(shifted.t_dyn.value == centred.t_dyn.value);
  REQUIRE(shifted.exchange.size() == 1);
  REQUIRE(shifted.exchange[0].levels.size() == centred.exchange[0].levels.size());
  for (std::size_t k = 0; k < shifted.exchange[0].levels.size(); ++k)
    CHECK(shifted.exchange[0].levels[k].t_star == doctest::Approx(20.0 * centred.exchange[0].levels[k].t_star));
}

TEST_CASE("Replica exchange with single-grain moves: states change, steps adapt, 1 and 2 threads, restart") {
  const auto& f = shared();
  const auto grain = [&](const std::string& name) {
    auto p = exchange_protocol(f, name);
    p.exchange_move = "grain";
    p.exchange_step = 0.3;
    return p;
  };
  const auto [p, one] = one_thread_exchange(f, grain, "g1.h5");
  for (const auto& d : one.exchange) {
    INFO(d.start);
    double moved = 0.0, accepted = 0.0;
    for (const auto& lv : d.levels) moved = std::max(moved, lv.new_state_fraction), accepted += lv.move_acceptance;
    CHECK(moved > 0.0);
    CHECK(accepted > 0.0);
    // The steps adapted during the burn-in (a grain move has a step, unlike a ball move).
    bool adapted = false;
    for (const auto& lv : d.levels) adapted = adapted || lv.step != doctest::Approx(p.exchange_step);
    CHECK(adapted);
  }
  const auto j = nlohmann::json::parse(std::ifstream(population_summary_path(p.output)));
  CHECK(j["exchange"]["move"] == "grain");
  check_threads_and_restart(f, "g", grain, one);
}

TEST_CASE("Replica exchange with runs of single-grain moves: hot levels take many per trial, 1 and 2 threads, restart") {
  const auto& f = shared();
  // Hot levels (T* 100 times the curve's usual centre) and the step at its largest from the start,
  // so that the burn-in's six sweeps can double the moves per trial where most trials are accepted.
  const auto grains = [&](const std::string& name) {
    auto p = exchange_protocol(f, name);
    p.exchange_move = "grains";
    p.exchange_step = 2.0;
    p.curve_centre = 100.0;
    return p;
  };
  const auto [p, one] = one_thread_exchange(f, grains, "m1.h5");
  for (const auto& d : one.exchange) {
    INFO(d.start);
    std::uint64_t most = 0;
    double moved = 0.0;
    for (const auto& lv : d.levels) {
      most = std::max(most, lv.grain_moves);
      moved = std::max(moved, lv.new_state_fraction);
      CHECK(lv.grain_moves >= 1);
      CHECK(lv.grain_moves <= 10 * 32);  // at most ten per grain
    }
    CHECK(most > 1);  // some level's trials are runs of moves
    CHECK(moved > 0.0);
  }
  const auto j = nlohmann::json::parse(std::ifstream(population_summary_path(p.output)));
  CHECK(j["exchange"]["move"] == "grains");
  CHECK(j["exchange"]["starts"][0]["levels"][0].contains("grain_moves"));
  check_threads_and_restart(f, "m", grains, one);
  // A step of 2 smaller radii is a single grain's largest, not every grain's.
  auto bad = grains("bad.h5");
  bad.exchange_step = 2.5;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_step = 2.5 is out of range; accepted: (0, 2]"),
                       std::invalid_argument);
  bad.exchange_move = "walk";
  bad.exchange_step = 1.0;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_step = 1 is out of range; accepted: (0, 0.5]"),
                       std::invalid_argument);
}

TEST_CASE("Replica exchange with a stress field: the field favours states that resist the shear, 1 and 2 threads, restart") {
  const auto& f = shared();
  const auto field = [&](const std::string& name, double h) {
    auto p = exchange_protocol(f, name);
    p.exchange_move = "grain";
    p.exchange_step = 0.3;
    p.start = "random";
    p.exchange_stress_field = h;
    // 24 sweeps: the tilt builds up over the chain's first sweeps (0.56, 0.71, 1.05 sd of tau at
    // 12, 24, 48 sweeps for +h against none), so a check at a fixed size needs a chain that moved.
    p.exchange_sweeps = 24;
    return p;
  };
  // tau = -sigma_yz V over every measured row of every level, and its spread.
  const auto tau = [&](const population_summary& s) {
    std::vector<double> t;
    for (std::size_t q = 1; q < s.starts[0].points.size(); ++q) {
      const auto& rows = s.starts[0].points[q].samples;
      for (Eigen::Index i = 0; i < rows.rows(); ++i) t.push_back(-rows(i, col_shear_stress) * f.start.box.volume());
    }
    return t;
  };
  set_thread_count(2);
  const auto flat = tau(f.run(field("h0.h5", 0.0)));
  REQUIRE(flat.size() > 10);
  double m0 = 0.0, v0 = 0.0;
  for (double t : flat) m0 += t / static_cast<double>(flat.size());
  for (double t : flat) v0 += (t - m0) * (t - m0) / static_cast<double>(flat.size());
  REQUIRE(v0 > 0.0);
  // A field of 5 / sd(tau): the prior exp(h tau) outweighs the states' spread in tau.
  const double h = 5.0 / std::sqrt(v0);
  set_thread_count(1);
  auto p = field("h1.h5", h);
  const auto one = f.run(p);
  const auto tilted = tau(one);
  double m1 = 0.0;
  for (double t : tilted) m1 += t / static_cast<double>(tilted.size());
  // The opposite field favours states that yield to the shear: the mean follows h's sign, and
  // the two tilts together span more than the flat measure's spread.
  const auto against = tau(f.run(field("h-1.h5", -h)));
  double m_1 = 0.0;
  for (double t : against) m_1 += t / static_cast<double>(against.size());
  INFO("<tau> without the field " << m0 << ", with h = " << h << ": " << m1 << ", with -h: " << m_1 << " (sd "
                                  << std::sqrt(v0) << ")");
  CHECK(m1 > m0);
  CHECK(m_1 < m0);
  CHECK(m1 > m_1 + std::sqrt(v0));
  const auto j = nlohmann::json::parse(std::ifstream(population_summary_path(p.output)));
  CHECK(j["exchange"]["stress_field"].get<double>() == doctest::Approx(h));
  check_threads_and_restart(f, "s", [&](const std::string& name) { return field(name, h); }, one);
  auto bad = field("bad.h5", std::numeric_limits<double>::infinity());
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("exchange_stress_field"), std::invalid_argument);
}
