// Observable checkpoints: saving into an archive mid-run and restoring into a fresh observable
// continues it bit for bit (the restored one and the original, fed the same later samples,
// give identical results); a foreign archive is refused by name.
#include <doctest/doctest.h>

#include "edwards/core/rng.hpp"
#include "edwards/observables/observables.hpp"

using namespace edwards;

namespace {

struct moving_grains {
  particle_state s;
  lees_edwards_box box{6.0, 0.05, 0.0};
  force_totals totals;
  std::vector<int> z;
  std::uint64_t step = 0;

  moving_grains() {
    s.species_table = {species::sphere("a", 0.5, 1.0), species::sphere("b", 0.35, 1.0)};
    s.resize({0, 1, 0, 1, 0, 1, 0, 1});
    const counter_rng rng(5);
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), 1);
      s.x.col(i) = 6.0 * vec3(u.u[0], u.u[1], u.u[2]);
    }
    z.assign(s.size(), 2);
  }
  // Random walk with wraps, so unwrapped coordinates and image counters change.
  void advance() {
    ++step;
    const counter_rng rng(9);
    box.advance(0.1);
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const auto g = rng.normal4(step, static_cast<std::uint64_t>(i), 2);
      s.v.col(i) = vec3(g.z[0], g.z[1], g.z[2]);
      s.w.col(i) = vec3(g.z[3], g.z[0], -g.z[1]);
      s.x.col(i) += 0.7 * s.v.col(i);
      box.wrap(s.x.col(i), s.v.col(i), s.image.col(i));
    }
    totals.energy = 1.0 + 0.01 * static_cast<double>(step);
    totals.virial = Eigen::Matrix3d::Identity() * static_cast<double>(step);
  }
  [[nodiscard]] observation obs() const {
    observation o{s, box, &totals, step, 0.1 * static_cast<double>(step)};
    o.contact_numbers = &z;
    return o;
  }
};

observable_set make_set() {
  observable_set set;
  set.add(energy{});
  set.add(pressure_tensor{});
  set.add(kinetic_temperature{});
  set.add(coordination{});
  set.add(velocity_profile{4});
  set.add(msd(2, 0));
  set.add(response(0.01, 3, 2, 0));
  return set;
}

void check_same(const std::vector<series>& a, const std::vector<series>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CAPTURE(a[k].name);
    CHECK(a[k].name == b[k].name);
    CHECK(a[k].columns == b[k].columns);
    CHECK(a[k].description == b[k].description);
    CHECK(a[k].step == b[k].step);
    CHECK(a[k].time == b[k].time);
    REQUIRE(a[k].values.rows() == b[k].values.rows());
    REQUIRE(a[k].values.cols() == b[k].values.cols());
    CHECK(a[k].values == b[k].values);  // bit for bit, NaN-free here
  }
}

}  // namespace

TEST_CASE("every observable restored from an archive continues bit for bit") {
  moving_grains g;
  auto original = make_set();
  // Origins at steps 0 and 4; samples every step (msd/response keep every second).
  for (int t = 0; t < 9; ++t) {
    if (t == 0 || t == 4) original.add_origin(g.obs());
    original.sample(g.obs());
    g.advance();
  }
  archive a;
  original.save(a, "obs");
  auto restored = make_set();
  restored.restore(a, "obs");
  check_same(original.result(), restored.result());
  for (int t = 0; t < 7; ++t) {
    if (t == 3) {
      original.add_origin(g.obs());
      restored.add_origin(g.obs());
    }
    original.sample(g.obs());
    restored.sample(g.obs());
    g.advance();
  }
  check_same(original.result(), restored.result());
  // The response signs of every origin survive too.
  const auto* r0 = original.find<response>();
  const auto* r1 = restored.find<response>();
  REQUIRE(r0->origin_count() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(r0->signs(k) == r1->signs(k));
}

TEST_CASE("an empty observable round-trips to a fresh one") {
  archive a;
  make_set().save(a, "obs");
  auto restored = make_set();
  restored.restore(a, "obs");
  check_same(make_set().result(), restored.result());
}

TEST_CASE("an archive of other observables or parameters is refused by name") {
  moving_grains g;
  auto set = make_set();
  set.add_origin(g.obs());
  set.sample(g.obs());
  archive a;
  set.save(a, "obs");
  observable_set other;
  other.add(pressure_tensor{});
  CHECK_THROWS_WITH_AS(other.restore(a, "obs"), doctest::Contains("obs.0"), std::invalid_argument);
  msd wrong_interval(3, 0);
  CHECK_THROWS_WITH_AS(wrong_interval.restore(a, "obs.5"), doctest::Contains("interval"), std::invalid_argument);
  velocity_profile wrong_bins(5);
  CHECK_THROWS_WITH_AS(wrong_bins.restore(a, "obs.4"), doctest::Contains("obs.4.bins"), std::invalid_argument);
  energy e;
  CHECK_THROWS_WITH_AS(e.restore(a, "missing"), doctest::Contains("missing"), std::invalid_argument);
}

TEST_CASE("integers beyond 2^53 are refused rather than rounded") {
  archive a;
  CHECK_THROWS_AS(a.put_integers("k", {(std::int64_t{1} << 53) + 1}), std::invalid_argument);
  a.put_integers("k", {-(std::int64_t{1} << 53), 7});
  CHECK(a.get_integers("k") == std::vector<std::int64_t>{-(std::int64_t{1} << 53), 7});
}
