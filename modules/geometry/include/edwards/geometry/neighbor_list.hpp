#pragma once
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "edwards/core/types.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// Half Verlet list (each pair once, i < j) in compressed-row form, built from a cell list.
// A pair is listed when its gap R_i + R_j - d is above -skin. The list is rebuilt only when
// the largest displacement since the last build, plus the change of the Lees-Edwards offset,
// could have brought an unlisted pair into contact; so it is correct for every shear offset.
class neighbor_list {
 public:
  explicit neighbor_list(double skin = 0.2) : skin_(skin) {}

  [[nodiscard]] double skin() const { return skin_; }

  // Rebuilds if needed; returns true when it did. moved as needs_rebuild's below: the grains
  // wrapped since the build (all 0 after a rebuild), whose listed image shifts no longer apply.
  bool update(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box,
              std::vector<std::uint8_t>& moved);
  // Unconditional rebuild.
  void build(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box);
  [[nodiscard]] bool needs_rebuild(const coords& x, const lees_edwards_box& box) const;
  // The same, and when no rebuild is needed, moved[i] = 1 for the grains wrapped across a face
  // since the build (their listed image shifts no longer apply), 0 for the others.
  [[nodiscard]] bool needs_rebuild(const coords& x, const lees_edwards_box& box, std::vector<std::uint8_t>& moved) const;

  // Neighbours j > i of grain i are neighbors()[begin(i) .. begin(i+1)).
  [[nodiscard]] std::int32_t begin(Eigen::Index i) const { return row_start_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const std::vector<std::int32_t>& row_start() const { return row_start_; }
  [[nodiscard]] const std::vector<std::int32_t>& neighbors() const { return neighbors_; }
  [[nodiscard]] std::size_t pair_count() const { return neighbors_.size(); }
  [[nodiscard]] std::uint64_t build_count() const { return builds_; }
  [[nodiscard]] bool empty() const { return row_start_.empty(); }

  // The periodic image of each listed pair at the build, so that the pair loop need not round:
  // code = (kx + 1) + 3 (ky + 2) + 15 (kz + 1) for the shifts minimum_image subtracted from
  // x_i - x_j (kz L along z, then kz D + ky L along y, kx L along x; |ky| <= 2 because of D),
  // no_shift when none. Valid
  // until the next build for pairs of grains that have not been wrapped (see needs_rebuild),
  // provided images_fixed(): the box is wide enough that a listed pair cannot change its
  // minimum image by moving within the skin. A wrap of the offset D forces a rebuild.
  static constexpr std::uint8_t no_shift = 22;
  [[nodiscard]] const std::vector<std::uint8_t>& image_codes() const { return image_code_; }
  [[nodiscard]] bool images_fixed() const { return images_fixed_; }

  // State needed to continue bit for bit after a restart: positions and strain at the last build.
  [[nodiscard]] const coords& positions_at_build() const { return x_at_build_; }
  [[nodiscard]] double strain_at_build() const { return strain_at_build_; }

  // The whole list as a value, for checkpoints: restore(save()) continues bit for bit.
  struct saved_state {
    double skin = 0.2;
    std::vector<std::int32_t> row_start, neighbors;
    coords positions_at_build;
    double strain_at_build = 0.0, length_at_build = 0.0, reach_at_build = 0.0;
    std::uint64_t builds = 0;
  };
  [[nodiscard]] saved_state save() const {
    return {skin_, row_start_, neighbors_, x_at_build_, strain_at_build_, length_at_build_, reach_at_build_, builds_};
  }
  void restore(saved_state s) {
    skin_ = s.skin;
    row_start_ = std::move(s.row_start);
    neighbors_ = std::move(s.neighbors);
    x_at_build_ = std::move(s.positions_at_build);
    strain_at_build_ = s.strain_at_build;
    length_at_build_ = s.length_at_build;
    reach_at_build_ = s.reach_at_build;
    builds_ = s.builds;
    // The image codes are a function of the build positions and box, so they are recomputed.
    compute_image_codes(lees_edwards_box(length_at_build_, 0.0, strain_at_build_));
  }

 private:
  void build_all_pairs(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box);
  void build_cells(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box, int cells);
  void compute_image_codes(const lees_edwards_box& box_at_build);

  double skin_;
  std::vector<std::int32_t> row_start_;
  std::vector<std::int32_t> neighbors_;
  coords x_at_build_;
  double strain_at_build_ = 0.0;
  double length_at_build_ = 0.0;
  double reach_at_build_ = 0.0;
  double offset_at_build_ = 0.0;
  std::uint64_t builds_ = 0;
  std::vector<std::uint8_t> image_code_;
  bool images_fixed_ = false;
  // Scratch kept between builds to avoid reallocations.
  std::vector<std::int32_t> cell_head_, cell_next_, cell_fill_;
  std::vector<std::array<int, 3>> cell_where_;
  std::vector<std::pair<std::int32_t, std::int32_t>> found_;
};

}  // namespace edwards
