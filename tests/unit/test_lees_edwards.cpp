// Lees-Edwards minimum image, position and velocity jumps, on hand-made cases.
#include <doctest/doctest.h>

#include "edwards/geometry/lees_edwards_box.hpp"

using namespace edwards;

TEST_CASE("Minimum image across the sheared z face picks up the offset") {
  lees_edwards_box box(10.0, 0.1, 0.25);  // offset D = 2.5
  REQUIRE(box.offset() == doctest::Approx(2.5));
  // i near the top, j near the bottom: j's upper image is at y + 2.5, z + 10.
  const vec3 xi(5.0, 5.0, 9.8), xj(5.0, 2.6, 0.1);
  int nz = 0;
  const vec3 d = box.minimum_image(vec3(xi - xj), nz);
  CHECK(nz == 1);
  CHECK(d.z() == doctest::Approx(-0.3));
  CHECK(d.y() == doctest::Approx(5.0 - (2.6 + 2.5)));
  CHECK(d.x() == doctest::Approx(0.0));
}

TEST_CASE("Offsets beyond L wrap; strain and offset agree modulo L") {
  lees_edwards_box box(4.0, 0.0, 1.3);  // strain L = 5.2 -> offset 1.2
  CHECK(box.offset() == doctest::Approx(1.2));
  box.set_strain(-0.1);
  CHECK(box.offset() == doctest::Approx(3.6));
}

TEST_CASE("A grain crossing the top face jumps in position and velocity") {
  lees_edwards_box box(10.0, 0.01, 0.3);  // D = 3, jump = 0.1
  vec3 x(1.0, 2.0, 10.2), v(0.0, 0.05, 0.0);
  Eigen::Vector3i img = Eigen::Vector3i::Zero();
  box.wrap(x, v, img);
  CHECK(x.z() == doctest::Approx(0.2));
  CHECK(x.y() == doctest::Approx(9.0));  // 2 - 3 + 10
  CHECK(v.y() == doctest::Approx(0.05 - 0.1));
  CHECK(img.z() == 1);
  CHECK(img.y() == -1);
  // ... and back across the bottom face restores it.
  x.z() -= 0.4;
  box.wrap(x, v, img);
  CHECK(x.y() == doctest::Approx(2.0));
  CHECK(v.y() == doctest::Approx(0.05));
  CHECK(img.z() == 0);
}

TEST_CASE("Minimum image is invariant under a full period of offset") {
  lees_edwards_box a(7.0, 0.0, 0.2), b(7.0, 0.0, 1.2);
  const vec3 d(1.0, -3.2, 6.5);
  CHECK((a.minimum_image(d) - b.minimum_image(d)).norm() < 1e-12);
}

TEST_CASE("Streaming profile is linear and zero at mid-height") {
  lees_edwards_box box(10.0, 1e-4);
  CHECK(box.streaming_velocity(5.0) == doctest::Approx(0.0));
  CHECK(box.streaming_velocity(10.0) - box.streaming_velocity(0.0) == doctest::Approx(box.velocity_jump()));
}
