// The pooled stage of `edwards reproduce`'s plan (apps/edwards/reproduce_plan.cpp): which forces
// each packing runs. The full run spends 1e-4 on its first packings only, ahead of the paper's
// two forces (so the pool's first force, f0, stays 1e-4); the quick run keeps 1e-4 alone on all.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "reproduce_plan.hpp"

using edwards::cli::reproduce_plan;
using strings = std::vector<std::string>;

TEST_CASE("reproduce plan: the full run's first packings add the larger force ahead of the paper's two") {
  auto p = reproduce_plan(false).pooled;
  REQUIRE(p.larger_force_packings >= 1);
  REQUIRE(p.larger_force_packings <= p.packings);
  CHECK(p.larger_forces == strings{"1e-4"});
  CHECK(p.fdt.forces == strings{"5e-5", "7.6e-5"});
  for (int k = 0; k < p.packings; ++k)
    CHECK(p.forces_of(k) == (k < p.larger_force_packings ? strings{"1e-4", "5e-5", "7.6e-5"} : p.fdt.forces));
  // --pooled-packings below the larger-force packings: all of them at every force.
  p.packings = 4;
  p.larger_force_packings = 6;
  CHECK(p.larger_packings() == 4);
  for (int k = 0; k < p.packings; ++k) CHECK(p.forces_of(k).size() == 3);
}

TEST_CASE("reproduce plan: the quick run's pooled packings run 1e-4 alone, all four") {
  const auto p = reproduce_plan(true).pooled;
  CHECK(p.packings == 4);
  CHECK(p.larger_packings() == 0);
  for (int k = 0; k < p.packings; ++k) CHECK(p.forces_of(k) == strings{"1e-4"});
}
