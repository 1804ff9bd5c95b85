#pragma once
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "edwards/core/species.hpp"
#include "edwards/core/types.hpp"

namespace edwards {

// The mutable run state, as a structure of arrays. Per-grain radius, mass and inertia are
// copied out of the species table so the contact loop reads them with one indexed load.
struct particle_state {
  std::vector<species> species_table;
  std::vector<int> type;            // index into species_table
  std::vector<std::int64_t> id;     // stable grain id, used in every output
  coords x;                         // positions, wrapped into the cell
  coords v;                         // velocities
  coords w;                         // angular velocities
  coords f;                         // forces
  coords torque;                    // torques
  images image;                     // periodic image counters (unwrapped x = x + image * L)
  Eigen::ArrayXd radius, mass, inertia;

  [[nodiscard]] std::size_t size() const { return type.size(); }
  [[nodiscard]] Eigen::Index n() const { return static_cast<Eigen::Index>(type.size()); }

  // Sets up n grains of the given types, all at rest at the origin.
  void resize(const std::vector<int>& types) {
    type = types;
    const auto count = n();
    id.resize(types.size());
    for (std::size_t i = 0; i < types.size(); ++i) id[i] = static_cast<std::int64_t>(i) + 1;
    x = coords::Zero(3, count);
    v = coords::Zero(3, count);
    w = coords::Zero(3, count);
    f = coords::Zero(3, count);
    torque = coords::Zero(3, count);
    image = images::Zero(3, count);
    refresh_per_grain();
  }

  // Re-derives radius, mass and inertia from the species table (after it or `type` changed).
  void refresh_per_grain() {
    const auto count = n();
    radius.resize(count);
    mass.resize(count);
    inertia.resize(count);
    for (Eigen::Index i = 0; i < count; ++i) {
      const auto t = type[static_cast<std::size_t>(i)];
      if (t < 0 || static_cast<std::size_t>(t) >= species_table.size())
        throw std::out_of_range("particle_state: grain type out of range of the species table");
      const auto& s = species_table[static_cast<std::size_t>(t)];
      radius[i] = s.radius;
      mass[i] = s.mass;
      inertia[i] = s.inertia;
    }
  }

  [[nodiscard]] double max_radius() const { return size() ? radius.maxCoeff() : 0.0; }

  // Grains of one species, in index order.
  [[nodiscard]] std::vector<Eigen::Index> members(int species_index) const {
    std::vector<Eigen::Index> out;
    for (Eigen::Index i = 0; i < n(); ++i)
      if (type[static_cast<std::size_t>(i)] == species_index) out.push_back(i);
    return out;
  }
};

}  // namespace edwards
