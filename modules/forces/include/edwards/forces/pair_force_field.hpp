#pragma once
#include <algorithm>
#include <chrono>
#include <vector>

#include "edwards/core/parallel.hpp"

#include "edwards/contact/contact_law.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/neighbor_list.hpp"

namespace edwards {

// The contact loop cuts the rows of the half list into blocks of about equal pair counts: 1
// block below 4,096 grains (a thread would cost more than it saves), else min(4, n / 2048).
// Block 0 adds into the state's forces, block b > 0 into a buffer of its own, and the buffers
// are added to the state grain by grain in block order. So every pair's arithmetic and every
// sum's order are fixed by n and the list: bit-identical results for any thread count
// (docs/performance.md); threads only decide which blocks run side by side.
[[nodiscard]] inline std::size_t pair_block_count(Eigen::Index n) {
  return static_cast<std::size_t>(std::clamp<Eigen::Index>(n < 4096 ? 1 : n / 2048, 1, 4));
}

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

  // Threads that run the loop's blocks (1: the calling thread only). The numbers do not depend
  // on it: the blocks and their reduction order are a function of the grain count alone.
  void set_threads(unsigned threads) { threads_ = std::max(1u, threads); }
  [[nodiscard]] unsigned threads() const { return threads_; }

  // Wall seconds spent so far in the list check and rebuilds, and in the contact loop (with its
  // reduction): the benchmark's per-phase profile. Two clock reads per evaluation.
  struct phase_seconds {
    double list = 0.0;
    double pairs = 0.0;
  };
  [[nodiscard]] const phase_seconds& phases() const { return phases_; }

  force_totals accumulate(particle_state& s, const lees_edwards_box& box, double dt, std::uint64_t /*step*/) {
    const auto t0 = std::chrono::steady_clock::now();
    refresh_list(s, box);
    const auto t1 = std::chrono::steady_clock::now();
    by_species_ = pair_table(s);
    const auto n = s.n();
    const auto nu = static_cast<std::size_t>(n);
    const std::size_t blocks = pair_block_count(n);
    z_.assign(nu, 0);
    if (blocks > 1) {
      f_buf_.resize((blocks - 1) * 3 * nu);
      t_buf_.resize((blocks - 1) * 3 * nu);
      z_buf_.resize((blocks - 1) * nu);
    }
    // Row boundaries: block b starts at the first row whose pairs begin at or after b / blocks
    // of all pairs.
    const auto& start = list_.row_start();
    std::vector<Eigen::Index> first(blocks + 1, n);
    first[0] = 0;
    for (std::size_t b = 1; b < blocks; ++b) {
      const auto target = static_cast<std::int32_t>(b * list_.pair_count() / blocks);
      first[b] = std::lower_bound(start.begin(), start.begin() + n, target) - start.begin();
    }
    std::vector<block_totals> part(blocks);
    parallel_for(blocks, std::min<unsigned>(threads_, static_cast<unsigned>(blocks)), [&](std::size_t b) {
      double* f = s.f.data();
      double* torque = s.torque.data();
      int* z = z_.data();
      if (b > 0) {
        f = f_buf_.data() + (b - 1) * 3 * nu;
        torque = t_buf_.data() + (b - 1) * 3 * nu;
        z = z_buf_.data() + (b - 1) * nu;
        std::fill(f, f + 3 * nu, 0.0);
        std::fill(torque, torque + 3 * nu, 0.0);
        std::fill(z, z + nu, 0);
      }
      part[b] = accumulate_rows(s, box, dt, first[b], first[b + 1], f, torque, z);
    });
    if (blocks > 1) reduce_blocks(s, blocks);
    force_totals out;
    double vir[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    for (const auto& p : part) {
      out.energy += p.energy;
      out.contacts += p.contacts;
      for (int a = 0; a < 9; ++a) vir[a] += p.virial[a];
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) out.virial(a, b) = vir[3 * a + b];
    const auto t2 = std::chrono::steady_clock::now();
    phases_.list += std::chrono::duration<double>(t1 - t0).count();
    phases_.pairs += std::chrono::duration<double>(t2 - t1).count();
    return out;
  }

 private:
  struct block_totals {
    double energy = 0.0;
    double virial[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // row-major r (x) F
    std::size_t contacts = 0;
  };

  // Rows [first_row, last_row) of the list, adding into f, torque and z (3n, 3n and n entries).
  // Writes only there and to the histories of these rows, so blocks run on threads side by side.
  // The loop is written on scalars rather than Eigen 3-vectors: SSE2 packets of two fit a
  // 3-vector badly, and the shuffles cost more than the arithmetic they vectorise.
  block_totals accumulate_rows(const particle_state& s, const lees_edwards_box& box, double dt, Eigen::Index first_row,
                               Eigen::Index last_row, double* f, double* torque, int* z) {
    const auto n = s.n();
    const std::int32_t* nbr = list_.neighbors().data();
    const std::int32_t* start = list_.row_start().data();
    const std::uint8_t* code = list_.image_codes().data();
    const bool images_fixed = list_.images_fixed() && moved_.size() == static_cast<std::size_t>(n);
    const std::uint8_t* moved = moved_.data();
    const double length = box.length();
    const double offset = box.offset();
    const double jump = box.velocity_jump();
    const bool by_species = by_species_;
    const std::size_t types = s.species_table.size();
    const int* type = s.type.data();
    const double* x = s.x.data();
    const double* v = s.v.data();
    const double* w = s.w.data();
    const double* radius = s.radius.data();
    const double* mass = s.mass.data();
    double energy = 0.0;
    double vir[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    std::size_t contacts = 0;
    for (Eigen::Index i = first_row; i < last_row; ++i) {
      const double* xi = x + 3 * i;
      const double* vi = v + 3 * i;
      const double* wi = w + 3 * i;
      const double ri = radius[i];
      const double mi = mass[i];
      const std::size_t ti_row = by_species ? static_cast<std::size_t>(type[i]) * types : 0;
      const bool i_fixed = images_fixed && !moved[i];
      double fi[3] = {0, 0, 0}, ti[3] = {0, 0, 0};
      const auto row_end = start[i + 1];
      for (auto k = start[i]; k < row_end; ++k) {
        const Eigen::Index j = nbr[k];
        const double* xj = x + 3 * j;
        double r[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
        double kz = 0.0;
        if (i_fixed && !moved[j]) {
          // The image found at the build, applied with the arithmetic of minimum_image.
          const auto c = code[k];
          if (c != neighbor_list::no_shift) {
            const double kx = static_cast<double>(c % 3) - 1.0;
            const double ky = static_cast<double>((c / 3) % 5) - 2.0;
            kz = static_cast<double>(c / 15) - 1.0;
            r[2] -= kz * length;
            r[1] -= kz * offset;
            r[1] -= ky * length;
            r[0] -= kx * length;
          }
        } else {
          int nz = 0;
          const vec3 m = box.minimum_image(vec3(r[0], r[1], r[2]), nz);
          r[0] = m.x();
          r[1] = m.y();
          r[2] = m.z();
          kz = nz;
        }
        const double rj = radius[j];
        const double sum = ri + rj;
        const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        if (d2 >= sum * sum) {
          if constexpr (Law::has_history) history_[static_cast<std::size_t>(k)] = history{};
          continue;
        }
        const double d = std::sqrt(d2);
        const double inv_d = 1.0 / d;  // one division, not three: the divider is the loop's bottleneck
        const double nx = r[0] * inv_d, ny = r[1] * inv_d, nz = r[2] * inv_d;
        contact_geometry g;
        g.n = vec3(nx, ny, nz);
        g.delta = sum - d;
        g.r_i = ri;
        g.r_j = rj;
        if (by_species) {
          const auto p = ti_row + static_cast<std::size_t>(type[j]);
          g.r_eff = r_eff_[p];
          g.m_eff = m_eff_[p];
        } else {
          g.r_eff = ri * rj / sum;
          const double mj = mass[j];
          g.m_eff = mi * mj / (mi + mj);
        }
        const double* vj = v + 3 * j;
        const double* wj = w + 3 * j;
        const double ux = vi[0] - vj[0];
        const double uy = vi[1] - vj[1] - kz * jump;
        const double uz = vi[2] - vj[2];
        const double vn = ux * nx + uy * ny + uz * nz;
        // v_t = u - v_n n - (R_i w_i + R_j w_j) x n
        const double ax = ri * wi[0] + rj * wj[0];
        const double ay = ri * wi[1] + rj * wj[1];
        const double az = ri * wi[2] + rj * wj[2];
        g.v_n = vn;
        g.v_t = vec3(ux - vn * nx - (ay * nz - az * ny), uy - vn * ny - (az * nx - ax * nz),
                     uz - vn * nz - (ax * ny - ay * nx));
        g.dt = dt;
        history dummy{};  // per call: blocks on other threads have their own
        history& h = Law::has_history ? history_[static_cast<std::size_t>(k)] : dummy;
        const contact_force c = law_.evaluate(g, h);
        const double fx = c.force.x(), fy = c.force.y(), fz = c.force.z();
        fi[0] += fx;
        fi[1] += fy;
        fi[2] += fz;
        double* fj = f + 3 * j;
        fj[0] -= fx;
        fj[1] -= fy;
        fj[2] -= fz;
        if constexpr (Law::has_history) {
          // Torques -R n x F_t on both grains.
          const double tx = c.tangential.x(), ty = c.tangential.y(), tz = c.tangential.z();
          const double cx = ny * tz - nz * ty, cy = nz * tx - nx * tz, cz = nx * ty - ny * tx;
          ti[0] -= ri * cx;
          ti[1] -= ri * cy;
          ti[2] -= ri * cz;
          double* tj = torque + 3 * j;
          tj[0] -= rj * cx;
          tj[1] -= rj * cy;
          tj[2] -= rj * cz;
        }
        energy += c.energy;
        vir[0] += r[0] * fx;
        vir[1] += r[0] * fy;
        vir[2] += r[0] * fz;
        vir[3] += r[1] * fx;
        vir[4] += r[1] * fy;
        vir[5] += r[1] * fz;
        vir[6] += r[2] * fx;
        vir[7] += r[2] * fy;
        vir[8] += r[2] * fz;
        ++contacts;
        ++z[i];
        ++z[j];
      }
      double* fo = f + 3 * i;
      double* to = torque + 3 * i;
      for (int a = 0; a < 3; ++a) {
        fo[a] += fi[a];
        to[a] += ti[a];
      }
    }
    block_totals out;
    out.energy = energy;
    std::copy(vir, vir + 9, out.virial);
    out.contacts = contacts;
    return out;
  }

  // state += buffer 1 + buffer 2 + ..., grain by grain in block order; grains split over threads.
  void reduce_blocks(particle_state& s, std::size_t blocks) {
    const auto nu = static_cast<std::size_t>(s.n());
    const std::size_t chunks = std::min<std::size_t>(threads_, blocks);
    parallel_for(chunks, static_cast<unsigned>(chunks), [&](std::size_t c) {
      const std::size_t begin = c * nu / chunks, end = (c + 1) * nu / chunks;
      double* f = s.f.data();
      double* torque = s.torque.data();
      for (std::size_t b = 1; b < blocks; ++b) {
        const double* fb = f_buf_.data() + (b - 1) * 3 * nu;
        const double* tb = t_buf_.data() + (b - 1) * 3 * nu;
        const int* zb = z_buf_.data() + (b - 1) * nu;
        for (std::size_t k = 3 * begin; k < 3 * end; ++k) {
          f[k] += fb[k];
          torque[k] += tb[k];
        }
        for (std::size_t i = begin; i < end; ++i) z_[i] += zb[i];
      }
    });
  }

  // Per species pair: R_eff and m_eff, as the loop would compute them from the grains' own radii
  // and masses (bit for bit), when those are their species' values. False if they are not.
  bool pair_table(const particle_state& s) {
    const auto& t = s.species_table;
    const std::size_t types = t.size();
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      const auto ti = static_cast<std::size_t>(s.type[static_cast<std::size_t>(i)]);
      if (ti >= types || s.radius[i] != t[ti].radius || s.mass[i] != t[ti].mass) return false;
    }
    r_eff_.resize(types * types);
    m_eff_.resize(types * types);
    for (std::size_t a = 0; a < types; ++a)
      for (std::size_t b = 0; b < types; ++b) {
        const double ri = t[a].radius, rj = t[b].radius, mi = t[a].mass, mj = t[b].mass;
        r_eff_[a * types + b] = ri * rj / (ri + rj);
        m_eff_[a * types + b] = mi * mj / (mi + mj);
      }
    return true;
  }

  // Rebuilds the list when needed, carrying each surviving pair's history over.
  void refresh_list(const particle_state& s, const lees_edwards_box& box) {
    if (!list_.needs_rebuild(s.x, box, moved_)) {
      if (history_.size() != list_.pair_count()) history_.assign(list_.pair_count(), history{});
      return;
    }
    moved_.assign(static_cast<std::size_t>(s.n()), 0);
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
  std::vector<std::uint8_t> moved_;  // grains wrapped since the list was built
  std::vector<double> r_eff_, m_eff_;
  bool by_species_ = false;
  unsigned threads_ = 1;
  std::vector<double> f_buf_, t_buf_;  // blocks 1.. of the loop: forces and torques, 3n each
  std::vector<int> z_buf_;
  phase_seconds phases_;
};

}  // namespace edwards
