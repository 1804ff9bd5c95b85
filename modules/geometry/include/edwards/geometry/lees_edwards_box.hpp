#pragma once
#include <cmath>

#include "edwards/core/types.hpp"

namespace edwards {

// A periodic cube of side L under simple shear by Lees-Edwards boundaries: flow along y,
// gradient along z, vorticity along x. The image across the top z face is displaced by the
// offset D = (strain L) mod L in y and moves with +shear_rate L in y. With shear_rate = 0 and
// strain = 0 this is an ordinary periodic cube.
class lees_edwards_box {
 public:
  lees_edwards_box() = default;
  explicit lees_edwards_box(double length, double shear_rate = 0.0, double strain = 0.0)
      : length_(length), shear_rate_(shear_rate), strain_(strain) {
    update_offset();
  }

  [[nodiscard]] double length() const { return length_; }
  [[nodiscard]] double volume() const { return length_ * length_ * length_; }
  [[nodiscard]] double shear_rate() const { return shear_rate_; }
  [[nodiscard]] double strain() const { return strain_; }
  // Offset of the upper image in y, in [0, L). Cached: the pair loop reads it for every pair.
  [[nodiscard]] double offset() const { return offset_; }
  // Velocity of the upper image relative to the cell, along y.
  [[nodiscard]] double velocity_jump() const { return shear_rate_ * length_; }

  void set_length(double length) {
    length_ = length;
    update_offset();
  }
  void set_shear_rate(double rate) { shear_rate_ = rate; }
  void set_strain(double strain) {
    strain_ = strain;
    update_offset();
  }
  void advance(double dt) {
    strain_ += shear_rate_ * dt;
    update_offset();
  }

  // Minimum-image separation of a pair (d = x_i - x_j) under any offset. `nz` receives the
  // number of z images crossed, so the pair's relative velocity can be corrected by
  // -nz * velocity_jump() along y.
  [[nodiscard]] vec3 minimum_image(vec3 d, int& nz) const {
    const double inv = 1.0 / length_;
    const double kz = round_nearest(d.z() * inv);
    d.z() -= kz * length_;
    d.y() -= kz * offset_;
    d.y() -= round_nearest(d.y() * inv) * length_;
    d.x() -= round_nearest(d.x() * inv) * length_;
    nz = static_cast<int>(kz);
    return d;
  }
  [[nodiscard]] vec3 minimum_image(const vec3& d) const {
    int nz = 0;
    return minimum_image(d, nz);
  }

  // Brings a grain back into [0, L)^3. Crossing a z face shifts y by -+D and the velocity
  // by -+shear_rate L (the grain enters the image moving with the other boundary).
  template <class X, class V, class I>
  void wrap(X&& x, V&& v, I&& image) const {
    while (x[2] >= length_) {
      x[2] -= length_;
      x[1] -= offset();
      v[1] -= velocity_jump();
      ++image[2];
    }
    while (x[2] < 0.0) {
      x[2] += length_;
      x[1] += offset();
      v[1] += velocity_jump();
      --image[2];
    }
    for (int k = 0; k < 2; ++k) {
      // Inside already (nearly always): no division (floor(x / L) is 0 there; dividing for every
      // grain every step was 7 % of an fdt run's time at 200 grains, by perf).
      if (x[k] >= 0.0 && x[k] < length_) continue;
      const double shift = std::floor(x[k] / length_);
      if (shift != 0.0) {
        x[k] -= shift * length_;
        image[k] += static_cast<int>(shift);
      }
      // Guard against x == L after the subtraction, by rounding.
      if (x[k] >= length_) {
        x[k] -= length_;
        ++image[k];
      }
    }
  }

  // Streaming (affine) velocity along y at height z: shear_rate (z - L/2).
  [[nodiscard]] double streaming_velocity(double z) const {
    return shear_rate_ * (z - 0.5 * length_);
  }

  // std::nearbyint (ties to even) without its library call, which it is unless SSE4.1 is on:
  // adding and subtracting 1.5 * 2^52 rounds to an integer in the default rounding mode, the
  // same value as nearbyint for |x| < 2^51 (up to the sign of a zero result).
  [[nodiscard]] static double round_nearest(double x) {
    constexpr double big = 0x1.8p52;
    return (x + big) - big;
  }

 private:
  void update_offset() {
    const double d = std::fmod(strain_ * length_, length_);
    offset_ = d < 0.0 ? d + length_ : d;
  }

  double length_ = 1.0;
  double shear_rate_ = 0.0;
  double strain_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace edwards
