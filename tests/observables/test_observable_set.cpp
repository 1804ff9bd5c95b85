// Type erasure: observables chosen at run time, forwarded samples and origins, concatenated
// results, typed access; and the concepts against near misses (compile-time).
#include <doctest/doctest.h>

#include "edwards/observables/observables.hpp"

using namespace edwards;

namespace {

// Near misses: no result(); sample() that takes the wrong argument.
struct no_result {
  void sample(const observation&) {}
  void reset() {}
  [[nodiscard]] std::string name() const { return "x"; }
};
struct wrong_sample {
  void sample(int) {}
  void reset() {}
  [[nodiscard]] std::string name() const { return "x"; }
  [[nodiscard]] std::vector<series> result() const { return {}; }
};

}  // namespace

static_assert(!observable<no_result>);
static_assert(!observable<wrong_sample>);
static_assert(observable<kinetic_temperature> && !multi_origin_observable<kinetic_temperature>);
static_assert(multi_origin_observable<msd> && multi_origin_observable<response>);
static_assert(observable<observable_set>);

TEST_CASE("An observable set forwards samples and origins and concatenates results") {
  particle_state s;
  s.species_table = {species::sphere("a", 0.5, 1.0), species::sphere("b", 0.3, 1.0)};
  s.resize({0, 0, 1, 1});
  const lees_edwards_box box(5.0);
  force_totals totals;
  totals.energy = 1.0;

  observable_set set;
  auto& m = set.add(msd(1));
  set.add(kinetic_temperature{});
  set.add(any_observable(energy{}));
  auto& chi = set.add(response(1e-4, 3));
  CHECK(set.size() == 4);
  CHECK(set.name() == "msd,kinetic_temperature,energy,response");

  const observation o0{s, box, &totals, 0, 0.0};
  CHECK(set.add_origin(o0) == 2);  // msd and response take origins, the others not
  set.sample(o0);
  s.x.row(0).array() += 0.5;
  set.sample({s, box, &totals, 1, 0.1});

  CHECK(m.origin_count() == 1);
  CHECK(&m == set.find<msd>());
  CHECK(set.find<velocity_profile>() == nullptr);
  CHECK(chi.signs(0).size() == 4);
  CHECK(m.per_origin().at(0).values(1, 0) == doctest::Approx(0.25));
  // msd: mean + 1 origin; kinetic temperature: 3; energy: 1; response: mean + 1 origin.
  const auto r = set.result();
  CHECK(r.size() == 8);
  CHECK(r[0].name == "msd");
  CHECK(r[2].name == "kinetic_temperature_x");
  CHECK(r[5].name == "energy");
  CHECK(r[5].samples() == 2);
  CHECK(r[6].name == "response");

  set.reset();
  CHECK(m.origin_count() == 0);
  CHECK(set.result()[5].samples() == 0);
}
