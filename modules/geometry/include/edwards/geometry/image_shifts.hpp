#pragma once
#include <cstdint>

#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// The periodic shifts that a neighbour list's image codes stand for under today's box
// (neighbor_list::image_codes), so that a contact loop subtracts a listed pair's shift instead of
// rounding x_i - x_j to its minimum image. Each shift k L or kz D (|k| <= 2) is an exact product,
// subtracted in minimum_image's order (z, then the offset and y, then x), so the separation has
// the same bits as box.minimum_image gives; a zero shift subtracts 0.0, which changes no bit. The
// table is built once per evaluation (the box changes between steps under shear).
class image_shifts {
 public:
  // code = (kx + 1) + 3 (ky + 2) + 15 (kz + 1), |kx|, |kz| <= 1, |ky| <= 2.
  static constexpr int codes = 45;

  explicit image_shifts(const lees_edwards_box& box) {
    const double length = box.length(), offset = box.offset();
    for (int c = 0; c < codes; ++c) {
      const double kx = static_cast<double>(c % 3) - 1.0;
      const double ky = static_cast<double>((c / 3) % 5) - 2.0;
      const double kz = static_cast<double>(c / 15) - 1.0;
      shift_[c][0] = kx != 0.0 ? kx * length : 0.0;
      shift_[c][1] = ky != 0.0 ? ky * length : 0.0;
      shift_[c][2] = kz != 0.0 ? kz * length : 0.0;
      shift_[c][3] = kz != 0.0 ? kz * offset : 0.0;
      shift_[c][4] = kz;
    }
  }

  // r = x_i - x_j becomes the separation to the pair's image: the listed one when `listed`
  // (neither grain wrapped since the build and the list's images are fixed), else the minimum
  // image. Returns kz, the z image crossed (the Lees-Edwards velocity jump's multiple).
  [[gnu::always_inline]] double separate(const lees_edwards_box& box, bool listed, std::uint8_t code,
                                         double r[3]) const {
    if (listed) {
      const double* sh = shift_[code];
      r[2] -= sh[2];
      r[1] -= sh[3];
      r[1] -= sh[1];
      r[0] -= sh[0];
      return sh[4];
    }
    int nz = 0;
    const vec3 mi = box.minimum_image(vec3(r[0], r[1], r[2]), nz);
    r[0] = mi.x();
    r[1] = mi.y();
    r[2] = mi.z();
    return nz;
  }

 private:
  double shift_[codes][5];
};

}  // namespace edwards
