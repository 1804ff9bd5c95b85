#include "edwards/geometry/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace edwards {

bool neighbor_list::needs_rebuild(const coords& x, const lees_edwards_box& box) const {
  std::vector<std::uint8_t> moved;
  return needs_rebuild(x, box, moved);
}

bool neighbor_list::needs_rebuild(const coords& x, const lees_edwards_box& box, std::vector<std::uint8_t>& moved) const {
  if (row_start_.empty() || x.cols() != x_at_build_.cols()) return true;
  // The offset wrapped around L: the listed image shifts of pairs across the z faces changed.
  if (std::abs(box.offset() - offset_at_build_) > 0.5 * box.length()) return true;
  // A listed-out pair closes by at most 2 max|displacement| + |change of offset| + the affine part
  // of a change of box size over the largest cutoff. The offset term is counted twice because a
  // grain that crossed a z face was shifted by the offset of that moment, which the minimum image
  // below undoes with today's offset. Displacements are taken from the rescaled build positions.
  const double scale = box.length() / length_at_build_;
  const double offset_change = std::abs(box.strain() - strain_at_build_) * box.length();
  const double budget = skin_ - 2.0 * offset_change - std::abs(scale - 1.0) * reach_at_build_;
  if (budget <= 0.0) return true;
  const double limit = 0.25 * budget * budget;  // (budget / 2)^2
  const double half = 0.5 * box.length();
  moved.assign(static_cast<std::size_t>(x.cols()), 0);
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    vec3 d = x.col(i) - scale * x_at_build_.col(i);
    // Displacements within the skin are their own minimum image; anything beyond half the box is
    // a wrap across a face since the build.
    if (!(std::abs(d.x()) < half && std::abs(d.y()) < half && std::abs(d.z()) < half)) {
      moved[static_cast<std::size_t>(i)] = 1;
      d = box.minimum_image(d);
    }
    if (d.squaredNorm() > limit) return true;
  }
  return false;
}

bool neighbor_list::update(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box,
                           std::vector<std::uint8_t>& moved) {
  if (!needs_rebuild(x, box, moved)) return false;
  build(x, radius, box);
  moved.assign(static_cast<std::size_t>(x.cols()), 0);
  return true;
}

void neighbor_list::build(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box) {
  const double reach = 2.0 * (radius.size() ? radius.maxCoeff() : 0.0) + skin_;
  const int cells = static_cast<int>(std::floor(box.length() / reach));
  // Three cells per side make the 27-cell stencil free of repeats; fewer means a small
  // system, where all pairs is cheap anyway.
  if (cells >= 3) build_cells(x, radius, box, cells);
  else build_all_pairs(x, radius, box);
  x_at_build_ = x;
  strain_at_build_ = box.strain();
  length_at_build_ = box.length();
  reach_at_build_ = reach;
  ++builds_;
  compute_image_codes(box);
}

void neighbor_list::compute_image_codes(const lees_edwards_box& box) {
  offset_at_build_ = box.offset();
  image_code_.assign(neighbors_.size(), no_shift);
  // Far from the half-box rounding points by more than the skin, so the codes stay exact.
  images_fixed_ = box.length() > 2.0 * (reach_at_build_ + skin_) && x_at_build_.cols() + 1 == static_cast<Eigen::Index>(row_start_.size());
  if (!images_fixed_) return;
  const double length = box.length();
  const double inv = 1.0 / length;
  for (std::size_t i = 0; i + 1 < row_start_.size(); ++i) {
    for (auto k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      const auto j = static_cast<Eigen::Index>(neighbors_[static_cast<std::size_t>(k)]);
      // The same arithmetic as lees_edwards_box::minimum_image.
      vec3 d = x_at_build_.col(static_cast<Eigen::Index>(i)) - x_at_build_.col(j);
      const double kz = lees_edwards_box::round_nearest(d.z() * inv);
      d.y() -= kz * box.offset();
      const double ky = lees_edwards_box::round_nearest(d.y() * inv);
      const double kx = lees_edwards_box::round_nearest(d.x() * inv);
      if (std::abs(kx) > 1.0 || std::abs(ky) > 2.0 || std::abs(kz) > 1.0) {
        images_fixed_ = false;  // grains outside the cell: leave it to minimum_image
        return;
      }
      image_code_[static_cast<std::size_t>(k)] =
          static_cast<std::uint8_t>((kx + 1.0) + 3.0 * (ky + 2.0) + 15.0 * (kz + 1.0));
    }
  }
}

void neighbor_list::build_all_pairs(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box) {
  const auto n = x.cols();
  row_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  neighbors_.clear();
  for (Eigen::Index i = 0; i < n; ++i) {
    row_start_[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(neighbors_.size());
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double cut = radius[i] + radius[j] + skin_;
      if (box.minimum_image(vec3(x.col(i) - x.col(j))).squaredNorm() < cut * cut)
        neighbors_.push_back(static_cast<std::int32_t>(j));
    }
  }
  row_start_[static_cast<std::size_t>(n)] = static_cast<std::int32_t>(neighbors_.size());
}

void neighbor_list::build_cells(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box,
                                int cells) {
  const auto n = x.cols();
  const auto nu = static_cast<std::size_t>(n);
  const double reach = 2.0 * radius.maxCoeff() + skin_;
  const double inv_cell = cells / box.length();
  auto cell_of = [&](double c) {
    int k = static_cast<int>(c * inv_cell);
    return std::clamp(k, 0, cells - 1);
  };
  auto index = [cells](int a, int b, int c) { return (c * cells + b) * cells + a; };
  const auto wrap = [cells](int k) { return ((k % cells) + cells) % cells; };
  const auto total = static_cast<std::size_t>(cells) * cells * cells;
  cell_head_.assign(total, -1);
  cell_next_.assign(nu, -1);
  cell_where_.resize(nu);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const std::array<int, 3> c{cell_of(x(0, i)), cell_of(x(1, i)), cell_of(x(2, i))};
    cell_where_[static_cast<std::size_t>(i)] = c;
    auto& head = cell_head_[static_cast<std::size_t>(index(c[0], c[1], c[2]))];
    cell_next_[static_cast<std::size_t>(i)] = head;
    head = static_cast<std::int32_t>(i);
  }

  // Each pair is found once, from a half stencil: the grain's own cell (later grains of its chain),
  // then the 13 cells "after" it (dx = 1 at dy = dz = 0; dy = 1 at dz = 0; every dx, dy at dz = 1).
  // Across the top z face the dz = 1 cells are those around where the sheared image of this grain's
  // y falls (the images move with the offset); the bottom layer never looks down, so a pair across
  // the face is found from its upper grain only. With three or more cells per side no cell is
  // visited twice. The pair (a, b) goes to row min(a, b); rows are then sorted.
  found_.clear();
  auto test = [&](Eigen::Index i, std::int32_t j) {
    const double cut = radius[i] + radius[j] + skin_;
    if (box.minimum_image(vec3(x.col(i) - x.col(j))).squaredNorm() < cut * cut) {
      const auto a = static_cast<std::int32_t>(i);
      found_.push_back(a < j ? std::pair{a, j} : std::pair{j, a});
    }
  };
  auto scan = [&](Eigen::Index i, int cell) {
    for (auto j = cell_head_[static_cast<std::size_t>(cell)]; j >= 0; j = cell_next_[static_cast<std::size_t>(j)]) test(i, j);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& c = cell_where_[static_cast<std::size_t>(i)];
    for (auto j = cell_next_[static_cast<std::size_t>(i)]; j >= 0; j = cell_next_[static_cast<std::size_t>(j)]) test(i, j);
    scan(i, index(wrap(c[0] + 1), c[1], c[2]));
    for (int dx = -1; dx <= 1; ++dx) scan(i, index(wrap(c[0] + dx), wrap(c[1] + 1), c[2]));
    int ylo = c[1] - 1;
    int yhi = c[1] + 1;
    if (c[2] + 1 >= cells) {
      const double y = x(1, i) - box.offset();
      ylo = static_cast<int>(std::floor((y - reach) * inv_cell));
      yhi = static_cast<int>(std::floor((y + reach) * inv_cell));
    }
    const int zc = wrap(c[2] + 1);
    for (int yc = ylo; yc <= yhi; ++yc)
      for (int dx = -1; dx <= 1; ++dx) scan(i, index(wrap(c[0] + dx), wrap(yc), zc));
  }

  // Compressed rows: count, prefix sums, fill, then sort each row (forward-only memory walks, and
  // the history carry-over is a merge).
  row_start_.assign(nu + 1, 0);
  for (const auto& [a, b] : found_) ++row_start_[static_cast<std::size_t>(a) + 1];
  for (std::size_t i = 0; i < nu; ++i) row_start_[i + 1] += row_start_[i];
  neighbors_.resize(found_.size());
  cell_fill_.assign(row_start_.begin(), row_start_.end() - 1);
  for (const auto& [a, b] : found_) neighbors_[static_cast<std::size_t>(cell_fill_[static_cast<std::size_t>(a)]++)] = b;
  for (std::size_t i = 0; i < nu; ++i)
    std::sort(neighbors_.begin() + row_start_[i], neighbors_.begin() + row_start_[i + 1]);
}

}  // namespace edwards
