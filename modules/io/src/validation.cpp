#include "edwards/io/validation.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

#include <fmt/format.h>

#include "edwards/geometry/neighbor_list.hpp"
#include "edwards/io/io_error.hpp"

namespace edwards::io {

namespace {

[[noreturn]] void refuse(const std::string& src, const std::string& field, const std::string& what) {
  throw io_error(src, field, what);
}

void check_finite(const coords& a, const std::string& src, const std::string& field) {
  for (Eigen::Index i = 0; i < a.cols(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(a(k, i)))
        refuse(src, fmt::format("{}[{}][{}]", field, i, k), fmt::format("value {} is not finite", a(k, i)));
}

void check_overlaps(const particle_state& s, const lees_edwards_box& box, const std::string& src, double max_fraction) {
  // A list holds every touching pair (and a few more, checked below). The skin widens its cells
  // so that there are at most ~8 N of them however small the grains are against the box.
  const double cells_wanted = std::max(3.0, std::floor(std::cbrt(8.0 * static_cast<double>(s.size()))));
  neighbor_list list(std::max(0.0, box.length() / cells_wanted - 2.0 * s.max_radius()));
  list.build(s.x, s.radius, box);
  for (Eigen::Index i = 0; i < s.n(); ++i) {
    for (auto k = list.begin(i); k < list.begin(i + 1); ++k) {
      const auto j = list.neighbors()[static_cast<std::size_t>(k)];
      const double d = box.minimum_image(vec3(s.x.col(i) - s.x.col(j))).norm();
      const double overlap = s.radius[i] + s.radius[j] - d;
      const double smaller = std::min(s.radius[i], s.radius[j]);
      if (overlap > max_fraction * smaller)
        refuse(src, "overlap",
               fmt::format("grains id {} and id {} (indices {}, {}) overlap by {} = {} x the smaller radius; "
                           "accepted: at most {} x the smaller radius",
                           s.id[static_cast<std::size_t>(i)], s.id[static_cast<std::size_t>(j)], i, j, overlap,
                           overlap / smaller, max_fraction));
    }
  }
}

}  // namespace

void validate_packing(const particle_state& s, const lees_edwards_box& box, const std::string& src,
                      const validation_options& opt) {
  const double L = box.length();
  if (!std::isfinite(L) || L <= 0.0) refuse(src, "box.length", fmt::format("value {}; accepted: finite, > 0", L));
  if (!std::isfinite(box.strain())) refuse(src, "box.strain", fmt::format("value {}; accepted: finite", box.strain()));
  if (!std::isfinite(box.shear_rate()))
    refuse(src, "box.shear_rate", fmt::format("value {}; accepted: finite", box.shear_rate()));

  const std::size_t n = s.size();
  if (n == 0 || n > opt.max_grains)
    refuse(src, "grains", fmt::format("N = {}; accepted: 1 .. {}", n, opt.max_grains));
  const auto cols = static_cast<Eigen::Index>(n);
  auto same = [&](const char* field, std::size_t m) {
    if (m != n) refuse(src, field, fmt::format("length {} differs from N = {} (number of types)", m, n));
  };
  same("id", s.id.size());
  same("position", static_cast<std::size_t>(s.x.cols()));
  same("velocity", static_cast<std::size_t>(s.v.cols()));
  same("angular_velocity", static_cast<std::size_t>(s.w.cols()));
  same("image", static_cast<std::size_t>(s.image.cols()));
  same("radius", static_cast<std::size_t>(s.radius.size()));
  same("mass", static_cast<std::size_t>(s.mass.size()));
  same("inertia", static_cast<std::size_t>(s.inertia.size()));

  if (s.species_table.empty()) refuse(src, "species", "the species table is empty; accepted: at least one species");
  for (std::size_t k = 0; k < s.species_table.size(); ++k) {
    const auto& sp = s.species_table[k];
    const auto field = [&](const char* what) { return fmt::format("species[{}] ('{}').{}", k, sp.name, what); };
    if (!(sp.radius > 0.0 && sp.radius < 0.5 * L))
      refuse(src, field("radius"), fmt::format("value {}; accepted: (0, L/2 = {})", sp.radius, 0.5 * L));
    if (!(sp.mass > 0.0 && std::isfinite(sp.mass)))
      refuse(src, field("mass"), fmt::format("value {}; accepted: finite, > 0", sp.mass));
    if (!(sp.inertia > 0.0 && std::isfinite(sp.inertia)))
      refuse(src, field("inertia"), fmt::format("value {}; accepted: finite, > 0", sp.inertia));
  }
  for (Eigen::Index i = 0; i < cols; ++i) {
    const int t = s.type[static_cast<std::size_t>(i)];
    if (t < 0 || static_cast<std::size_t>(t) >= s.species_table.size())
      refuse(src, fmt::format("species[{}]", i),
             fmt::format("value {}; accepted: 0 .. {}", t, s.species_table.size() - 1));
    const auto& sp = s.species_table[static_cast<std::size_t>(t)];
    if (s.radius[i] != sp.radius)
      refuse(src, fmt::format("radius[{}]", i),
             fmt::format("value {} differs from its species' radius {}", s.radius[i], sp.radius));
    if (s.mass[i] != sp.mass)
      refuse(src, fmt::format("mass[{}]", i), fmt::format("value {} differs from its species' mass {}", s.mass[i], sp.mass));
  }
  {
    std::unordered_set<std::int64_t> ids;
    ids.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      if (!ids.insert(s.id[i]).second)
        refuse(src, fmt::format("id[{}]", i), fmt::format("value {} is a duplicate; accepted: unique ids", s.id[i]));
  }
  check_finite(s.x, src, "position");
  check_finite(s.v, src, "velocity");
  check_finite(s.w, src, "angular_velocity");
  const double lo = -opt.position_tolerance * L, hi = L * (1.0 + opt.position_tolerance);
  for (Eigen::Index i = 0; i < cols; ++i)
    for (int k = 0; k < 3; ++k)
      if (!(s.x(k, i) >= lo && s.x(k, i) < hi))
        refuse(src, fmt::format("position[{}][{}]", i, k),
               fmt::format("value {} is outside the box; accepted: [0, L = {}) within {} L", s.x(k, i), L,
                           opt.position_tolerance));
  if (std::isfinite(opt.max_overlap_fraction)) check_overlaps(s, box, src, opt.max_overlap_fraction);
}

}  // namespace edwards::io
