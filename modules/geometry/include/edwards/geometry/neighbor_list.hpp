#pragma once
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

  // Rebuilds if needed; returns true when it did.
  bool update(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box);
  // Unconditional rebuild.
  void build(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box);
  [[nodiscard]] bool needs_rebuild(const coords& x, const lees_edwards_box& box) const;

  // Neighbours j > i of grain i are neighbors()[begin(i) .. begin(i+1)).
  [[nodiscard]] std::int32_t begin(Eigen::Index i) const { return row_start_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const std::vector<std::int32_t>& row_start() const { return row_start_; }
  [[nodiscard]] const std::vector<std::int32_t>& neighbors() const { return neighbors_; }
  [[nodiscard]] std::size_t pair_count() const { return neighbors_.size(); }
  [[nodiscard]] std::uint64_t build_count() const { return builds_; }
  [[nodiscard]] bool empty() const { return row_start_.empty(); }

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
  }

 private:
  void build_all_pairs(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box);
  void build_cells(const coords& x, const Eigen::ArrayXd& radius, const lees_edwards_box& box, int cells);

  double skin_;
  std::vector<std::int32_t> row_start_;
  std::vector<std::int32_t> neighbors_;
  coords x_at_build_;
  double strain_at_build_ = 0.0;
  double length_at_build_ = 0.0;
  double reach_at_build_ = 0.0;
  std::uint64_t builds_ = 0;
  // Scratch kept between builds to avoid reallocations.
  std::vector<std::int32_t> cell_head_, cell_next_;
};

}  // namespace edwards
