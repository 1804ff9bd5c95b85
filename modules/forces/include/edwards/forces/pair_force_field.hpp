#pragma once
#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include "edwards/core/parallel.hpp"

#include "edwards/contact/contact_law.hpp"
#include "edwards/forces/contact_block.hpp"
#include "edwards/forces/force_field.hpp"
#include "edwards/geometry/image_shifts.hpp"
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

// The contact loop over the half neighbour list, the contact law inlined and evaluated over
// blocks of touching pairs (accumulate_rows). The per-contact history lives in an array parallel
// to the list and is carried across rebuilds by matching (i, j); it is erased as soon as a pair
// is found apart.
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
    layout_ = {};  // another list: its blocks are laid out again
  }

  // Threads that run the loop's blocks (1: the calling thread only). The numbers do not depend
  // on it: the blocks and their reduction order are a function of the grain count alone.
  void set_threads(unsigned threads) { threads_ = std::max(1u, threads); }
  [[nodiscard]] unsigned threads() const { return threads_; }

  // Whether the law's blocks run four lanes wide (AVX2; default when the processor has it) or
  // two (SSE2). The same bits either way (tested); the switch is for that test and the benchmark.
  void set_wide_lanes(bool wide) { wide_ = wide && avx2_available(); }
  [[nodiscard]] bool wide_lanes() const { return wide_; }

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
    const auto& lay = layout(n, blocks);
    const auto& first = lay.first;
    std::vector<block_totals> part(blocks);
    parallel_for(blocks, std::min<unsigned>(threads_, static_cast<unsigned>(blocks)), [&](std::size_t b) {
      double* f = s.f.data();
      double* torque = s.torque.data();
      int* z = z_.data();
      if (b > 0) {
        // Only the grains this block's pairs can touch need a zeroed slot (rows [first_b,
        // first_b+1) and their neighbours): a spatially ordered packing keeps that near n / blocks.
        const auto [lo, hi] = lay.touched[b];
        f = f_buf_.data() + (b - 1) * 3 * nu;
        torque = t_buf_.data() + (b - 1) * 3 * nu;
        z = z_buf_.data() + (b - 1) * nu;
        std::fill(f + 3 * lo, f + 3 * hi, 0.0);
        std::fill(torque + 3 * lo, torque + 3 * hi, 0.0);
        std::fill(z + lo, z + hi, 0);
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

  // Everything a block of contacts needs from the state and the box, read once per call.
  struct loop_inputs {
    const std::int32_t* nbr;
    const std::uint8_t* code;
    const std::uint8_t* moved;
    bool images_fixed;
    const int* type;
    std::size_t types;
    bool by_species;
    const double *x, *v, *w, *radius, *mass;
    double jump, dt;
  };
  // The row whose force and torque on i are being summed (flushed when the row changes, so every
  // sum has the order of the row-by-row loop), and the block's totals.
  struct row_sums {
    Eigen::Index i = -1;
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
  };
  using block_t = contact_block<Law>;

  // Rows [first_row, last_row) of the list, adding into f, torque and z (3n, 3n and n entries).
  // Writes only there and to the histories of these rows, so blocks run on threads side by side.
  // Two passes: the first finds the touching pairs (branch-free: every listed pair is written to
  // the next slot of a block, which advances only when it touches); when a block is full, its
  // data are gathered, the law runs over it in one vectorised loop (contact_block.hpp), and the
  // results are added to the grains in list order.
  block_totals accumulate_rows(const particle_state& s, const lees_edwards_box& box, double dt, Eigen::Index first_row,
                               Eigen::Index last_row, double* f, double* torque, int* z) {
    const auto n = s.n();
    const loop_inputs in{list_.neighbors().data(),
                         list_.image_codes().data(),
                         moved_.data(),
                         list_.images_fixed() && moved_.size() == static_cast<std::size_t>(n),
                         s.type.data(),
                         s.species_table.size(),
                         by_species_,
                         s.x.data(),
                         s.v.data(),
                         s.w.data(),
                         s.radius.data(),
                         s.mass.data(),
                         box.velocity_jump(),
                         dt};
    const std::int32_t* start = list_.row_start().data();
    const image_shifts shifts(box);
    block_totals out;
    row_sums row;
    block_t b;
    int count = 0;  // b.count, kept in a register (b's int arrays could alias it)
    for (Eigen::Index i = first_row; i < last_row; ++i) {
      const double* xi = in.x + 3 * i;
      const double ri = in.radius[i];
      const bool i_fixed = in.images_fixed && !in.moved[i];
      const auto row_end = start[i + 1];
      for (auto k = start[i]; k < row_end; ++k) {
        const std::int32_t j = in.nbr[k];
        const double* xj = in.x + 3 * j;
        double r[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
        const double kz = shifts.separate(box, i_fixed && !in.moved[j], in.code[k], r);
        const double sum = ri + in.radius[j];
        const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        const bool touching = !(d2 >= sum * sum);
        const int c = count;
        if constexpr (Law::has_history) {
          // Every listed pair's history goes to the next slot and is reset in the list: a pair
          // apart keeps the reset, a touching one gets the law's update back at the flush.
          history& h = history_[static_cast<std::size_t>(k)];
          if constexpr (lane_contact_law<Law>) {
            double st[Law::lane_state];
            Law::pack(h, st);
            for (std::size_t q = 0; q < Law::lane_state; ++q) b.state[q][c] = st[q];
          } else {
            b.hist[c] = h;
          }
          h = history{};
        }
        b.k[c] = k;
        b.i[c] = static_cast<std::int32_t>(i);
        b.j[c] = j;
        b.rx[c] = r[0];
        b.ry[c] = r[1];
        b.rz[c] = r[2];
        b.d2[c] = d2;
        b.sum[c] = sum;
        b.kz[c] = kz;
        count = c + static_cast<int>(touching);
        if (count == block_t::lanes) {
          b.count = count;
          flush(b, in, row, out, f, torque, z);
          count = 0;
        }
      }
    }
    b.count = count;
    flush(b, in, row, out, f, torque, z);
    close_row(row, f, torque);
    return out;
  }

  void close_row(row_sums& row, double* f, double* torque) const {
    if (row.i < 0) return;
    double* fo = f + 3 * row.i;
    double* to = torque + 3 * row.i;
    for (int a = 0; a < 3; ++a) {
      fo[a] += row.f[a];
      to[a] += row.t[a];
      row.f[a] = 0.0;
      row.t[a] = 0.0;
    }
  }

  // Gathers the block's contacts, evaluates the law over them and adds the results, in list order.
  void flush(block_t& b, const loop_inputs& in, row_sums& row, block_totals& out, double* f, double* torque,
             int* z) {
    const int m = b.count;
    if (m == 0) return;
    for (int c = 0; c < m; ++c) {
      const auto i = b.i[c], j = b.j[c];
      const double ri = in.radius[i], rj = in.radius[j];
      b.r_i[c] = ri;
      b.r_j[c] = rj;
      if (in.by_species) {
        const auto p = static_cast<std::size_t>(in.type[i]) * in.types + static_cast<std::size_t>(in.type[j]);
        b.r_eff[c] = r_eff_[p];
        b.m_eff[c] = m_eff_[p];
      } else {
        const double mi = in.mass[i], mj = in.mass[j];
        b.r_eff[c] = ri * rj / b.sum[c];
        b.m_eff[c] = mi * mj / (mi + mj);
      }
      const double* vi = in.v + 3 * i;
      const double* vj = in.v + 3 * j;
      const double kz = b.kz[c];
      b.ux[c] = vi[0] - vj[0];
      b.uy[c] = vi[1] - vj[1] - kz * in.jump;
      b.uz[c] = vi[2] - vj[2];
      if constexpr (has_tangential_forces<Law>()) {  // frictionless: no spins in the law
        const double* wi = in.w + 3 * i;
        const double* wj = in.w + 3 * j;
        b.ax[c] = ri * wi[0] + rj * wj[0];
        b.ay[c] = ri * wi[1] + rj * wj[1];
        b.az[c] = ri * wi[2] + rj * wj[2];
      }
    }
    evaluate_block(law_, b, in.dt, wide_);
    // Local copies of the running sums, so that they stay in registers (the stores to f and
    // torque could otherwise alias them).
    row_sums r = row;
    block_totals t = out;
    for (int c = 0; c < m; ++c) {
      const auto i = b.i[c], j = b.j[c];
      if (i != r.i) {
        close_row(r, f, torque);
        r.i = i;
      }
      const double fx = b.fx[c], fy = b.fy[c], fz = b.fz[c];
      r.f[0] += fx;
      r.f[1] += fy;
      r.f[2] += fz;
      double* fj = f + 3 * j;
      fj[0] -= fx;
      fj[1] -= fy;
      fj[2] -= fz;
      if constexpr (has_tangential_forces<Law>()) {
        // Torques -R n x F_t on both grains.
        const double ri = b.r_i[c], rj = b.r_j[c];
        const double cx = b.cx[c], cy = b.cy[c], cz = b.cz[c];
        r.t[0] -= ri * cx;
        r.t[1] -= ri * cy;
        r.t[2] -= ri * cz;
        double* tj = torque + 3 * j;
        tj[0] -= rj * cx;
        tj[1] -= rj * cy;
        tj[2] -= rj * cz;
      }
      if constexpr (Law::has_history) {
        history& h = history_[static_cast<std::size_t>(b.k[c])];
        if constexpr (lane_contact_law<Law>) {
          double st[Law::lane_state];
          for (std::size_t q = 0; q < Law::lane_state; ++q) st[q] = b.state[q][c];
          Law::unpack(st, h);
        } else {
          h = b.hist[c];
        }
      }
      t.energy += b.energy[c];
      const double rc[3] = {b.rx[c], b.ry[c], b.rz[c]};
      const double fc[3] = {fx, fy, fz};
      for (int a = 0; a < 3; ++a)
        for (int e = 0; e < 3; ++e) t.virial[3 * a + e] += rc[a] * fc[e];
      ++t.contacts;
      ++z[i];
      ++z[j];
    }
    row = r;
    out = t;
    b.count = 0;
  }

  // The blocks of the loop, a function of the list alone, laid out once per list (a rebuild or
  // restore()): block b's rows start at the first row whose pairs begin at or after b / blocks
  // of all pairs; touched[b] (b > 0) holds the grains [lo, hi) its pairs can write, its rows and
  // their neighbours.
  struct block_layout {
    std::uint64_t build = static_cast<std::uint64_t>(-1);
    std::vector<Eigen::Index> first;
    std::vector<std::pair<std::size_t, std::size_t>> touched;
  };
  const block_layout& layout(Eigen::Index n, std::size_t blocks) {
    if (layout_.build == list_.build_count() && layout_.first.size() == blocks + 1) return layout_;
    const auto& start = list_.row_start();
    const auto& nbr = list_.neighbors();
    auto& first = layout_.first;
    first.assign(blocks + 1, n);
    first[0] = 0;
    for (std::size_t b = 1; b < blocks; ++b) {
      const auto target = static_cast<std::int32_t>(b * list_.pair_count() / blocks);
      first[b] = std::lower_bound(start.begin(), start.begin() + n, target) - start.begin();
    }
    layout_.touched.assign(blocks, {0, 0});
    for (std::size_t b = 1; b < blocks; ++b) {
      std::size_t lo = static_cast<std::size_t>(first[b]), hi = static_cast<std::size_t>(first[b + 1]);
      for (auto k = start[static_cast<std::size_t>(first[b])]; k < start[static_cast<std::size_t>(first[b + 1])]; ++k) {
        const auto j = static_cast<std::size_t>(nbr[static_cast<std::size_t>(k)]);
        lo = std::min(lo, j);
        hi = std::max(hi, j + 1);
      }
      layout_.touched[b] = {lo, hi};
    }
    layout_.build = list_.build_count();
    return layout_;
  }

  // state += buffer 1 + buffer 2 + ..., grain by grain in block order (a buffer adds only where
  // its block touched: elsewhere it holds zeros); grains split over threads.
  void reduce_blocks(particle_state& s, std::size_t blocks) {
    const auto nu = static_cast<std::size_t>(s.n());
    const std::size_t chunks = std::min<std::size_t>(threads_, blocks);
    parallel_for(chunks, static_cast<unsigned>(chunks), [&](std::size_t c) {
      const std::size_t begin = c * nu / chunks, end = (c + 1) * nu / chunks;
      double* f = s.f.data();
      double* torque = s.torque.data();
      for (std::size_t b = 1; b < blocks; ++b) {
        const std::size_t from = std::max(begin, layout_.touched[b].first), to = std::min(end, layout_.touched[b].second);
        if (from >= to) continue;
        const double* fb = f_buf_.data() + (b - 1) * 3 * nu;
        const double* tb = t_buf_.data() + (b - 1) * 3 * nu;
        const int* zb = z_buf_.data() + (b - 1) * nu;
        for (std::size_t k = 3 * from; k < 3 * to; ++k) {
          f[k] += fb[k];
          torque[k] += tb[k];
        }
        for (std::size_t i = from; i < to; ++i) z_[i] += zb[i];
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
  bool wide_ = avx2_available();
  std::vector<double> f_buf_, t_buf_;  // blocks 1.. of the loop: forces and torques, 3n each
  std::vector<int> z_buf_;
  block_layout layout_;
  phase_seconds phases_;
};

}  // namespace edwards
