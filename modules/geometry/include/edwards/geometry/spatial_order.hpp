#pragma once
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "edwards/core/state.hpp"
#include "edwards/geometry/lees_edwards_box.hpp"

namespace edwards {

// An order of the grains in which neighbours in space are neighbours in memory, so the contact
// loop walks its partners' data from cache: by z slab, then y cell, then x cell, cells of side
// about `cell` (e.g. the neighbour-list reach). Under shear along y grains flow along y and barely
// move in z, so the z slabs keep their members and the locality lasts for the whole run. Ties keep
// the current order. Returns order[k] = index of the grain that goes to position k.
inline std::vector<Eigen::Index> spatial_order(const coords& x, const lees_edwards_box& box, double cell) {
  if (!(cell > 0.0)) throw std::invalid_argument("spatial_order: cell must be > 0");
  const double l = box.length();
  const int cells = std::max(1, static_cast<int>(std::floor(l / cell)));
  std::vector<long> key(static_cast<std::size_t>(x.cols()));
  for (Eigen::Index i = 0; i < x.cols(); ++i) {
    auto c = [&](int k) { return static_cast<long>(std::clamp(static_cast<int>(x(k, i) / l * cells), 0, cells - 1)); };
    key[static_cast<std::size_t>(i)] = (c(2) * cells + c(1)) * cells + c(0);
  }
  std::vector<Eigen::Index> order(static_cast<std::size_t>(x.cols()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
  });
  return order;
}

// Puts grain order[k] at position k: every per-grain array moves, ids included, so outputs keyed
// by id are unchanged. Only before a run, or with everything indexed by grain (contact histories,
// neighbour lists, observables' references) rebuilt afterwards: those are not permuted here.
inline void reorder(particle_state& s, const std::vector<Eigen::Index>& order) {
  const auto n = s.n();
  if (static_cast<Eigen::Index>(order.size()) != n)
    throw std::invalid_argument("reorder: order has " + std::to_string(order.size()) + " entries for " +
                                std::to_string(n) + " grains");
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (const auto i : order) {
    if (i < 0 || i >= n || seen[static_cast<std::size_t>(i)])
      throw std::invalid_argument("reorder: order is not a permutation of 0.." + std::to_string(n - 1));
    seen[static_cast<std::size_t>(i)] = 1;
  }
  const particle_state old = s;
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = order[static_cast<std::size_t>(k)];
    const auto ku = static_cast<std::size_t>(k), iu = static_cast<std::size_t>(i);
    s.type[ku] = old.type[iu];
    s.id[ku] = old.id[iu];
    s.x.col(k) = old.x.col(i);
    s.v.col(k) = old.v.col(i);
    s.w.col(k) = old.w.col(i);
    s.f.col(k) = old.f.col(i);
    s.torque.col(k) = old.torque.col(i);
    s.image.col(k) = old.image.col(i);
    s.radius[k] = old.radius[i];
    s.mass[k] = old.mass[i];
    s.inertia[k] = old.inertia[i];
  }
}

}  // namespace edwards
