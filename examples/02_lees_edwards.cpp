// Example 02: Lees-Edwards boundaries, the sheared periodic cell.
//
// What it teaches
//  - The geometry of the paper's shear: flow along y, gradient along z, vorticity along x. The
//    image of the cell above the top z face is shifted by the offset D = (strain L) mod L in y and
//    moves with velocity +shear_rate L in y (lees_edwards_box, edwards/geometry/lees_edwards_box.hpp).
//  - Minimum image across the sheared face: undo the z image, shift y by the offset, then wrap
//    y and x as in an ordinary periodic box. minimum_image() also says how many z images were
//    crossed (nz), so the pair's relative velocity gets -nz shear_rate L in y: the velocity jump.
//  - wrap(): a grain leaving through the top face re-enters at the bottom shifted by -D in y and
//    with its velocity reduced by shear_rate L, so its velocity relative to the local streaming
//    flow v_y = shear_rate (z - L/2) is unchanged.
//
// What it checks (exit code 1 if not): the minimum image equals a brute-force search over the 75
// nearest images; two grains moving with the streaming flow on either side of the sheared face
// have a relative velocity of shear_rate dz (the affine value), not shear_rate L; wrapping keeps
// the peculiar velocity and the unwrapped position.
#include <cmath>
#include <cstdio>

#include <fmt/core.h>

#include "edwards/geometry/lees_edwards_box.hpp"

using namespace edwards;

int main() {
  const double length = 10.0, rate = 1e-4, strain = 0.37;
  const lees_edwards_box box(length, rate, strain);
  fmt::print("box L = {}, shear rate {}, strain {} -> offset D = {:.3f}, velocity jump {:.1e}\n", length, rate, strain,
             box.offset(), box.velocity_jump());
  int failures = 0;
  const auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "FAILED: %s\n", what);
      ++failures;
    }
  };

  // 1. A grain just below the top face and one just above the bottom face: they are neighbours
  //    through the sheared face, at a y distance that depends on the offset.
  const vec3 top(4.0, 2.0, 9.8), bottom(4.3, 5.4, 0.1);
  int nz = 0;
  const vec3 d = box.minimum_image(top - bottom, nz);
  fmt::print("x_top - x_bottom = ({:.2f}, {:.2f}, {:.2f}); minimum image = ({:.3f}, {:.3f}, {:.3f}), nz = {}\n",
             (top - bottom).x(), (top - bottom).y(), (top - bottom).z(), d.x(), d.y(), d.z(), nz);

  // Brute force: the image of `bottom` in cell (kx, ky, kz) sits at bottom + (kx L, ky L + kz D, kz L).
  double best = 1e300;
  for (int kz = -1; kz <= 1; ++kz)
    for (int ky = -2; ky <= 2; ++ky)
      for (int kx = -2; kx <= 2; ++kx) {
        const vec3 image = bottom + vec3(kx * length, ky * length + kz * box.offset(), kz * length);
        best = std::min(best, (top - image).norm());
      }
  check(std::abs(d.norm() - best) < 1e-12, "minimum image is the nearest of all images");
  check(nz == 1, "the pair is connected through the top face (one z image)");

  // 2. The velocity jump. Both grains move with the streaming flow at their own height. Seen
  //    through the face, `bottom` is the image at z + L, which moves faster by rate L.
  const double v_top = box.streaming_velocity(top.z()), v_bottom = box.streaming_velocity(bottom.z());
  const double naive = v_top - v_bottom;                       // ~ rate L: wrong neighbour velocity
  const double relative = v_top - v_bottom - nz * box.velocity_jump();  // what the pair loop uses
  fmt::print("relative v_y: naive {:.3e}, with the jump {:.3e}, affine rate * dz = {:.3e}\n", naive, relative,
             rate * d.z());
  check(std::abs(relative - rate * d.z()) < 1e-15, "relative velocity across the face is the affine rate * dz");

  // 3. Wrapping through the top face: position shifted by -D, velocity by -rate L; the velocity
  //    relative to the local flow (the "peculiar" velocity) is the same before and after.
  vec3 x(1.0, 3.0, length + 0.05), v(0.0, box.streaming_velocity(length + 0.05) + 2e-5, 0.0);
  Eigen::Vector3i image(0, 0, 0);
  const double peculiar_before = v.y() - box.streaming_velocity(x.z());
  const vec3 x_before = x;
  box.wrap(x, v, image);
  const double peculiar_after = v.y() - box.streaming_velocity(x.z());
  fmt::print("wrapped: z {:.2f} -> {:.2f}, y {:.2f} -> {:.2f}, image z {}, peculiar v_y {:.2e} -> {:.2e}\n",
             x_before.z(), x.z(), x_before.y(), x.y(), image.z(), peculiar_before, peculiar_after);
  check(std::abs(peculiar_after - peculiar_before) < 1e-15, "wrap keeps the velocity relative to the local flow");
  check(image.z() == 1 && x.z() >= 0.0 && x.z() < length, "wrap brings the grain back into the cell");
  // Unwrapped position (what the mean-square displacement uses, along x and z): x + image L.
  check(std::abs(x.z() + image.z() * length - x_before.z()) < 1e-12, "unwrapped z is continuous");

  fmt::print("\n{}\n", failures == 0 ? "all checks passed" : "SOME CHECKS FAILED");
  return failures == 0 ? 0 : 1;
}
