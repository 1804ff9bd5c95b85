#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "edwards/analysis/annealing_scheduler.hpp"

using namespace edwards;

namespace {

// A toy dynamics that records, for every step, the parameters in force when it was taken, and
// integrates x' = T (so its state depends on the whole parameter history).
struct toy {
  std::uint64_t n = 0;
  double t = 0.0;
  double x = 0.0;
  std::map<std::string, double, std::less<>> params{{"T", 0.0}, {"gamma", 0.0}};
  std::vector<std::map<std::string, double, std::less<>>> log;  // log[i] = parameters at step i

  void step() {
    log.push_back(params);
    x += 0.5 * params.at("T");
    ++n;
    t += 0.5;
  }
  void set_parameter(std::string_view name, double v) {
    const auto it = params.find(name);
    if (it == params.end()) throw std::invalid_argument("toy: unknown parameter " + std::string(name));
    it->second = v;
  }
  [[nodiscard]] double time() const { return t; }
  [[nodiscard]] std::uint64_t step_count() const { return n; }
};
static_assert(schedulable<toy>);

struct record {
  std::string stage;
  std::uint64_t local_step, global_step;
  double x;
  bool operator==(const record&) const = default;
};

std::vector<double> logged(const toy& d, const std::string& name, std::size_t from = 0) {
  std::vector<double> v;
  for (std::size_t i = from; i < d.log.size(); ++i) v.push_back(d.log[i].at(name));
  return v;
}

// Three stages: linear ramp on the local step, geometric on the stage fraction, piecewise on
// the global step; each records into `out`.
std::vector<stage<toy>> protocol(std::vector<record>& out) {
  auto rec = [&out](const toy& d, const stage<toy>& s, std::uint64_t k) {
    out.push_back({s.name, k, d.step_count(), d.x});
  };
  std::vector<stage<toy>> st(3);
  st[0].name = "ramp";
  st[0].duration = 4;
  st[0].parameters["T"] = linear_schedule(1.0, 2.0, 4.0);
  st[0].parameters["gamma"] = constant_schedule(0.5);
  st[0].record = periodic(2);
  st[0].on_record = rec;
  st[1].name = "quench";
  st[1].duration = 4;
  st[1].clock = schedule_clock::local_fraction;
  st[1].parameters["T"] = geometric_schedule(1e-8, 1e-10, 1.0);
  st[1].record = always();
  st[1].on_record = rec;
  st[2].name = "hold";
  st[2].duration = 3;
  st[2].clock = schedule_clock::global_step;
  st[2].parameters["T"] = piecewise_schedule({{constant_schedule(5.0), 9.0}, {constant_schedule(6.0), 1.0}});
  st[2].record = on(3);
  st[2].on_record = rec;
  return st;
}

}  // namespace

TEST_CASE("parameters are applied before each step from the stage clock") {
  std::vector<record> rec;
  const auto stages = protocol(rec);
  toy d;
  annealing_scheduler<toy> sch;
  CHECK(sch.run(d, stages));
  CHECK(d.n == 11);
  CHECK(sch.position() == scheduler_position{0, 3, 0});
  const auto T = logged(d, "T");
  // Ramp: local steps 0..3 of a ramp over 4 steps (the end value would be the 5th step's).
  CHECK(T[0] == 1.0);
  CHECK(T[1] == doctest::Approx(1.25));
  CHECK(T[2] == doctest::Approx(1.5));
  CHECK(T[3] == doctest::Approx(1.75));
  // Quench on the fraction k / 4: one half decade per step, geometric in log space.
  for (int k = 0; k < 4; ++k)
    CHECK(std::log10(T[static_cast<std::size_t>(4 + k)]) == doctest::Approx(-8.0 - 0.5 * k).epsilon(1e-12));
  // Hold on the global step 8, 9, 10: the piecewise switches at 9.
  CHECK(T[8] == 5.0);
  CHECK(T[9] == 6.0);
  CHECK(T[10] == 6.0);
  // gamma was set in the first stage only and keeps its value afterwards.
  CHECK(logged(d, "gamma") == std::vector<double>(11, 0.5));

  // Records after local steps 2 and 4 of the ramp, after every quench step, on step 3 of hold.
  std::vector<std::uint64_t> local, global;
  for (const auto& r : rec) {
    local.push_back(r.local_step);
    global.push_back(r.global_step);
  }
  CHECK(local == std::vector<std::uint64_t>{2, 4, 1, 2, 3, 4, 3});
  CHECK(global == std::vector<std::uint64_t>{2, 4, 5, 6, 7, 8, 11});
  CHECK(rec[1].x == doctest::Approx(0.5 * (1.0 + 1.25 + 1.5 + 1.75)));
}

TEST_CASE("branches start from independent copies of the same saved dynamics") {
  toy saved;
  for (int i = 0; i < 3; ++i) saved.step();
  const toy before = saved;

  std::vector<std::vector<stage<toy>>> paths(2, std::vector<stage<toy>>(1));
  paths[0][0].name = "hot";
  paths[0][0].duration = 5;
  paths[0][0].parameters["T"] = constant_schedule(2.0);
  paths[1][0].name = "cold";
  paths[1][0].duration = 2;
  paths[1][0].parameters["T"] = constant_schedule(-1.0);
  std::vector<std::uint64_t> seen_paths;
  for (auto& p : paths) {
    p[0].record = always();
    p[0].on_record = [&](const toy&, const stage<toy>&, std::uint64_t) { seen_paths.push_back(0); };
  }
  annealing_scheduler<toy> sch;
  paths[1][0].on_record = [&](const toy&, const stage<toy>&, std::uint64_t) {
    seen_paths.push_back(sch.position().path);
  };
  const auto finals = sch.run_paths(saved, paths);
  REQUIRE(finals.size() == 2);
  CHECK(saved.log == before.log);  // the saved state is untouched
  CHECK(finals[0].n == 8);
  CHECK(finals[1].n == 5);
  CHECK(finals[0].x == doctest::Approx(5.0));   // 0 + 5 * 0.5 * 2
  CHECK(finals[1].x == doctest::Approx(-1.0));  // 0 + 2 * 0.5 * (-1)
  // Both histories begin with the shared 3 steps, then only their own values.
  CHECK(logged(finals[0], "T", 3) == std::vector<double>(5, 2.0));
  CHECK(logged(finals[1], "T", 3) == std::vector<double>(2, -1.0));
  CHECK(logged(finals[1], "T", 0).front() == 0.0);
  CHECK(seen_paths == std::vector<std::uint64_t>{0, 0, 0, 0, 0, 1, 1});
}

TEST_CASE("stop at any step + resume from a copy gives the uninterrupted sequence") {
  std::vector<record> ref_rec;
  const auto ref_stages = protocol(ref_rec);
  toy ref;
  annealing_scheduler<toy>().run(ref, ref_stages);

  for (std::uint64_t stop_after = 1; stop_after <= 11; ++stop_after) {
    CAPTURE(stop_after);
    std::vector<record> rec;
    const auto stages = protocol(rec);
    toy d;
    annealing_scheduler<toy> sch;
    std::uint64_t taken = 0;
    sch.set_stop([&](const scheduler_position&) { return ++taken == stop_after; });
    const bool finished = sch.run(d, stages);
    CHECK(finished == (stop_after == 11));
    CHECK(d.n == stop_after);
    const scheduler_position pos = sch.position();  // what a checkpoint would store
    // Normalized: a completed stage is reported as the start of the next one.
    if (pos.stage < stages.size()) CHECK(pos.local_step < stages[pos.stage].duration);
    else CHECK(pos.local_step == 0);

    toy restored = d;  // the checkpointed dynamics
    annealing_scheduler<toy> again;
    CHECK(again.resume(restored, stages, pos));
    CHECK(restored.log == ref.log);
    CHECK(restored.x == ref.x);
    CHECK(rec == ref_rec);
  }
}

TEST_CASE("request_stop from a callback, and branched runs resume exactly") {
  std::vector<std::vector<stage<toy>>> paths(3, std::vector<stage<toy>>(2));
  for (std::size_t p = 0; p < 3; ++p) {
    paths[p][0] = {"ramp", 4, {{"T", linear_schedule(1.0, double(p + 2), 4.0)}}, schedule_clock::local_step, {}, {}};
    paths[p][1] = {"hold", 3, {{"gamma", constant_schedule(double(p))}}, schedule_clock::local_step, {}, {}};
  }
  toy start;
  const auto ref = annealing_scheduler<toy>().run_paths(start, paths);

  annealing_scheduler<toy> sch;
  paths[1][1].record = on(2);
  paths[1][1].on_record = [&](const toy&, const stage<toy>&, std::uint64_t) { sch.request_stop(); };
  auto partial = sch.run_paths(start, paths);
  REQUIRE(partial.size() == 2);
  CHECK(sch.position() == scheduler_position{1, 1, 2});
  CHECK(partial[0].log == ref[0].log);
  paths[1][1].on_record = {};
  const auto finals = annealing_scheduler<toy>().resume_paths(start, paths, partial, sch.position());
  REQUIRE(finals.size() == 3);
  for (std::size_t p = 0; p < 3; ++p) CHECK(finals[p].log == ref[p].log);

  CHECK_THROWS_AS((void)sch.resume_paths(start, paths, partial, {0, 1, 2}), std::invalid_argument);
}

TEST_CASE("invalid positions and empty schedules are rejected") {
  std::vector<record> rec;
  auto stages = protocol(rec);
  toy d;
  annealing_scheduler<toy> sch;
  CHECK_THROWS_AS(sch.resume(d, stages, {0, 4, 0}), std::invalid_argument);
  CHECK_THROWS_AS(sch.resume(d, stages, {0, 0, 5}), std::invalid_argument);
  CHECK_THROWS_AS(sch.resume(d, stages, {0, 3, 1}), std::invalid_argument);
  CHECK(sch.resume(d, stages, {0, 3, 0}));  // already finished: nothing to do
  CHECK(d.n == 0);
  stages[1].parameters["gamma"] = schedule{};
  CHECK_THROWS_AS(sch.run(d, stages), std::invalid_argument);
  stages[1].parameters.erase("gamma");
  stages[1].parameters["unknown"] = constant_schedule(1.0);
  CHECK_THROWS_AS(sch.run(d, stages), std::invalid_argument);  // the dynamics' own error
}
