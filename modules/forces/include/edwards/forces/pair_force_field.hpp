#pragma once
#include <algorithm>
#include <vector>

#include "edwards/contact/contact_law.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/neighbor_list.hpp"

namespace edwards {

// The contact loop: one generic pass over the half neighbour list, with the contact law inlined.
// The per-contact history lives in an array parallel to the list and is carried across rebuilds
// by matching (i, j); it is erased as soon as a pair is found apart.
template <contact_law Law>
class pair_force_field {
 public:
  using history = typename Law::history;

  explicit pair_force_field(Law law = {}, double skin = 0.2) : law_(law), list_(skin) {}

  [[nodiscard]] const Law& law() const { return law_; }
  Law& law() { return law_; }
  [[nodiscard]] const neighbor_list& list() const { return list_; }
  [[nodiscard]] const std::vector<history>& histories() const { return history_; }
  std::vector<history>& histories() { return history_; }
  // Contacts per grain found by the last evaluation.
  [[nodiscard]] const std::vector<int>& contact_numbers() const { return z_; }

  // Restores a saved list and its histories (checkpoint restart).
  void restore(neighbor_list list, std::vector<history> h) {
    list_ = std::move(list);
    history_ = std::move(h);
  }
  neighbor_list& mutable_list() { return list_; }

  force_totals accumulate(particle_state& s, const lees_edwards_box& box, double dt, std::uint64_t /*step*/) {
    refresh_list(s, box);
    force_totals out;
    const auto n = s.n();
    z_.assign(static_cast<std::size_t>(n), 0);
    const auto& nbr = list_.neighbors();
    const auto& start = list_.row_start();
    const double jump = box.velocity_jump();
    for (Eigen::Index i = 0; i < n; ++i) {
      const vec3 xi = s.x.col(i);
      const vec3 vi = s.v.col(i);
      const vec3 wi = s.w.col(i);
      const double ri = s.radius[i];
      const double mi = s.mass[i];
      vec3 fi = vec3::Zero();
      vec3 ti = vec3::Zero();
      const auto row_end = start[static_cast<std::size_t>(i) + 1];
      for (auto k = start[static_cast<std::size_t>(i)]; k < row_end; ++k) {
        const auto j = static_cast<Eigen::Index>(nbr[static_cast<std::size_t>(k)]);
        int nz = 0;
        const vec3 r = box.minimum_image(vec3(xi - s.x.col(j)), nz);
        const double rj = s.radius[j];
        const double sum = ri + rj;
        const double d2 = r.squaredNorm();
        if (d2 >= sum * sum) {
          if constexpr (Law::has_history) history_[static_cast<std::size_t>(k)] = history{};
          continue;
        }
        const double d = std::sqrt(d2);
        contact_geometry g;
        g.n = r / d;
        g.delta = sum - d;
        g.r_i = ri;
        g.r_j = rj;
        g.r_eff = ri * rj / sum;
        const double mj = s.mass[j];
        g.m_eff = mi * mj / (mi + mj);
        vec3 vij = vi - s.v.col(j);
        vij.y() -= nz * jump;
        g.v_n = vij.dot(g.n);
        g.v_t = vij - g.v_n * g.n - (ri * wi + rj * s.w.col(j)).cross(g.n);
        g.dt = dt;
        history dummy{};
        history& h = Law::has_history ? history_[static_cast<std::size_t>(k)] : dummy;
        const contact_force c = law_.evaluate(g, h);
        fi += c.force;
        s.f.col(j) -= c.force;
        const vec3 nxt = g.n.cross(c.tangential);
        ti -= ri * nxt;
        s.torque.col(j) -= rj * nxt;
        out.energy += c.energy;
        out.virial.noalias() += r * c.force.transpose();
        ++out.contacts;
        ++z_[static_cast<std::size_t>(i)];
        ++z_[static_cast<std::size_t>(j)];
      }
      s.f.col(i) += fi;
      s.torque.col(i) += ti;
    }
    return out;
  }

 private:
  // Rebuilds the list when needed, carrying each surviving pair's history over.
  void refresh_list(const particle_state& s, const lees_edwards_box& box) {
    if (!list_.needs_rebuild(s.x, box)) {
      if (history_.size() != list_.pair_count()) history_.assign(list_.pair_count(), history{});
      return;
    }
    if constexpr (!Law::has_history) {
      list_.build(s.x, s.radius, box);
    } else {
      const auto old_start = list_.row_start();
      const auto old_nbr = list_.neighbors();
      std::vector<history> old_hist = std::move(history_);
      list_.build(s.x, s.radius, box);
      history_.assign(list_.pair_count(), history{});
      if (old_hist.size() != old_nbr.size() || old_start.size() != list_.row_start().size()) return;
      const auto& start = list_.row_start();
      const auto& nbr = list_.neighbors();
      for (std::size_t i = 0; i + 1 < start.size(); ++i) {
        // Both rows are sorted by j: a merge finds the survivors.
        auto o = old_start[i];
        const auto o_end = old_start[i + 1];
        for (auto k = start[i]; k < start[i + 1] && o < o_end; ++k) {
          while (o < o_end && old_nbr[static_cast<std::size_t>(o)] < nbr[static_cast<std::size_t>(k)]) ++o;
          if (o < o_end && old_nbr[static_cast<std::size_t>(o)] == nbr[static_cast<std::size_t>(k)])
            history_[static_cast<std::size_t>(k)] = old_hist[static_cast<std::size_t>(o)];
        }
      }
    }
  }

  Law law_;
  neighbor_list list_;
  std::vector<history> history_;
  std::vector<int> z_;
};

}  // namespace edwards
