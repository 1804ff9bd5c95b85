// shear and fdt order a large input spatially and leave a small one alone: each grain keeps its
// id and position (only its place in memory moves), the record says which was done.
#include <doctest/doctest.h>

#include <map>

#include "edwards/core/rng.hpp"
#include "edwards/protocols/input_order.hpp"

using namespace edwards;

namespace {

io::loaded_packing random_input(int n) {
  io::loaded_packing p;
  p.state.species_table = paper_species();
  p.state.resize(std::vector<int>(static_cast<std::size_t>(n), 0));
  p.box = lees_edwards_box(40.0);
  const counter_rng rng(5);
  for (Eigen::Index i = 0; i < p.state.n(); ++i) {
    const auto u = rng.uniform4(0, static_cast<std::uint64_t>(i), rng_stream::packing);
    p.state.x.col(i) = 40.0 * vec3(u.u[0], u.u[1], u.u[2]);
  }
  return p;
}

}  // namespace

TEST_CASE("A large input is put in spatial order with ids and positions kept together; a small one is not") {
  for (int n : {200, static_cast<int>(spatial_order_min_grains)}) {
    INFO(n);
    const auto in = random_input(n);
    io::run_metadata meta;
    const auto out = in_spatial_order(in, meta);
    const bool large = n >= spatial_order_min_grains;
    REQUIRE(meta.find("input_spatially_ordered") != nullptr);
    CHECK(std::get<std::int64_t>(*meta.find("input_spatially_ordered")) == (large ? 1 : 0));
    std::map<std::int64_t, Eigen::Index> where;
    for (Eigen::Index i = 0; i < in.state.n(); ++i) where[in.state.id[static_cast<std::size_t>(i)]] = i;
    bool same_order = true, kept = true;
    for (Eigen::Index k = 0; k < out.state.n(); ++k) {
      const auto i = where.at(out.state.id[static_cast<std::size_t>(k)]);
      same_order = same_order && i == k;
      kept = kept && out.state.x.col(k) == in.state.x.col(i);
    }
    CHECK(kept);
    CHECK(same_order == !large);
    if (large) {
      // In order: z slabs never decrease along memory.
      const double cell = 2.2 * in.state.max_radius();
      const int cells = static_cast<int>(std::floor(40.0 / cell));
      bool monotone = true;
      for (Eigen::Index k = 1; k < out.state.n(); ++k)
        monotone = monotone && static_cast<int>(out.state.x(2, k) / 40.0 * cells) >=
                                   static_cast<int>(out.state.x(2, k - 1) / 40.0 * cells);
      CHECK(monotone);
    }
  }
}
