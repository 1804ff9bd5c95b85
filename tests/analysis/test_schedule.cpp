#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "edwards/analysis/schedule.hpp"

using namespace edwards;

TEST_CASE("constant and linear schedules: start, middle, end and clamping") {
  const constant_schedule c(2.5);
  CHECK(c.value(-1.0) == 2.5);
  CHECK(c.value(1e9) == 2.5);
  const linear_schedule l(1.0, 3.0, 10.0);
  CHECK(l.value(0.0) == 1.0);
  CHECK(l.value(5.0) == doctest::Approx(2.0));
  CHECK(l.value(10.0) == 3.0);
  CHECK(l.value(-4.0) == 1.0);  // before the start: start value
  CHECK(l.value(25.0) == 3.0);  // after the end: end value
  CHECK_THROWS_AS(linear_schedule(1.0, 2.0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(constant_schedule(NAN), std::invalid_argument);
}

TEST_CASE("geometric schedule interpolates linearly in log space") {
  const geometric_schedule g(3e-8, 3e-10, 100.0);
  CHECK(g.value(0.0) == 3e-8);
  CHECK(g.value(100.0) == 3e-10);
  CHECK(g.value(50.0) == doctest::Approx(3e-9).epsilon(1e-12));  // geometric mean of the ends
  // Equal times give equal factors: log value is linear in t.
  for (double t : {10.0, 37.0, 81.0})
    CHECK(std::log(g.value(t)) ==
          doctest::Approx(std::log(3e-8) + (std::log(3e-10) - std::log(3e-8)) * t / 100.0).epsilon(1e-13));
  CHECK(g.value(200.0) == 3e-10);
  CHECK_THROWS_AS(geometric_schedule(0.0, 1.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(geometric_schedule(1.0, -1.0, 1.0), std::invalid_argument);
}

TEST_CASE("type-erased schedule and piecewise composition") {
  schedule s = linear_schedule(0.0, 1.0, 4.0);
  CHECK(s(2.0) == doctest::Approx(0.5));
  CHECK(s.describe() == "linear(0, 1, 4)");
  const schedule empty;
  CHECK(empty.empty());
  CHECK_THROWS_AS((void)empty.value(0.0), std::logic_error);

  // Hold 1 for 10, ramp 1 -> 3 over 20, then decay geometrically 3 -> 0.3 over 10.
  const piecewise_schedule p({{constant_schedule(1.0), 10.0},
                              {linear_schedule(1.0, 3.0, 20.0), 20.0},
                              {geometric_schedule(3.0, 0.3, 10.0), 10.0}});
  CHECK(p.total_duration() == 40.0);
  CHECK(p.value(-1.0) == 1.0);
  CHECK(p.value(5.0) == 1.0);
  CHECK(p.value(10.0) == 1.0);  // start of the ramp segment
  CHECK(p.value(20.0) == doctest::Approx(2.0));
  CHECK(p.value(30.0) == 3.0);  // start of the geometric segment
  CHECK(p.value(35.0) == doctest::Approx(std::sqrt(0.9)));
  CHECK(p.value(40.0) == doctest::Approx(0.3));
  CHECK(p.value(1e6) == doctest::Approx(0.3));  // holds the last end value
  // Piecewise is itself a schedule and nests.
  const schedule nested = piecewise_schedule({{p, 40.0}, {constant_schedule(7.0), 1.0}});
  CHECK(nested(35.0) == doctest::Approx(std::sqrt(0.9)));
  CHECK(nested(40.5) == 7.0);
  CHECK_THROWS_AS(piecewise_schedule({}), std::invalid_argument);
  CHECK_THROWS_AS(piecewise_schedule({{constant_schedule(1.0), -1.0}}), std::invalid_argument);
  CHECK_THROWS_AS(piecewise_schedule({{schedule{}, 1.0}}), std::invalid_argument);
}

TEST_CASE("parse_schedule reads what describe writes") {
  const piecewise_schedule p({{constant_schedule(3e-8), 1000.0}, {geometric_schedule(3e-8, 3e-10, 1e5), 1e5},
                              {linear_schedule(-0.5, 0.25, 3.0), 3.0}});
  const schedule back = parse_schedule(p.describe());
  CHECK(back.describe() == p.describe());
  for (double t : {-1.0, 0.0, 500.0, 1000.0, 5e4, 1.01e5, 1.01e5 + 1.5, 2e5}) CHECK(back(t) == p.value(t));
  CHECK(parse_schedule(" 4.5 ")(3.0) == 4.5);
  CHECK(parse_schedule("geometric( 1, 100 , 2 )")(1.0) == doctest::Approx(10.0));
  CHECK_THROWS_AS((void)parse_schedule("ramp(1, 2, 3)"), std::invalid_argument);
  CHECK_THROWS_AS((void)parse_schedule("linear(1, 2)"), std::invalid_argument);
  CHECK_THROWS_AS((void)parse_schedule("constant(1) trailing"), std::invalid_argument);
  CHECK_THROWS_AS((void)parse_schedule("piecewise(constant(1) 5)"), std::invalid_argument);
  CHECK_THROWS_AS((void)parse_schedule("geometric(0, 1, 1)"), std::invalid_argument);
}
