#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "edwards/contact/contact_law.hpp"

namespace edwards {

// How many doubles a law's history packs into in a lane (0 for a law without a lane form).
template <contact_law Law>
[[nodiscard]] constexpr std::size_t lane_state_of() {
  if constexpr (lane_contact_law<Law>)
    return Law::lane_state;
  else
    return 0;
}

// A block of touching pairs, found by the pair loop's first pass, as a structure of arrays of
// plain doubles: a law with a lane form (lane_contact_law) is evaluated over it in one loop
// that GCC vectorises (two lanes with SSE2, four with AVX2); any other contact_law one contact
// at a time, its histories kept as they are. docs/performance.md says why and what it gains.
template <contact_law Law>
struct contact_block {
  static constexpr std::size_t state_size = lane_state_of<Law>();
  static constexpr int lanes = 64;  // ~14 kB: inside L1 with the grains' data; 32 and 128 were no faster
  int count = 0;
  // From the first pass, in list order.
  std::int32_t k[lanes], i[lanes], j[lanes];
  double rx[lanes], ry[lanes], rz[lanes];  // x_i - x_j at the minimum image
  double d2[lanes], sum[lanes];            // |r|^2, R_i + R_j
  double kz[lanes];                        // the image's shift along z (-1, 0, 1)
  // Gathered per contact before the law.
  double r_i[lanes], r_j[lanes], r_eff[lanes], m_eff[lanes];
  double ux[lanes], uy[lanes], uz[lanes];  // v_i - v_j (with the Lees-Edwards jump)
  double ax[lanes], ay[lanes], az[lanes];  // R_i w_i + R_j w_j
  double state[state_size > 0 ? state_size : 1][lanes];  // the packed histories, updated by the law
  struct none {};
  // The histories of a law without a lane form.
  [[no_unique_address]] std::conditional_t<lane_contact_law<Law>, none, typename Law::history[lanes]> hist;
  // Results: force on i, n x F_t (for the torques -R n x F_t), stored energy.
  double fx[lanes], fy[lanes], fz[lanes];
  double cx[lanes], cy[lanes], cz[lanes];
  double energy[lanes];
};

// Contact c of a block, its geometry computed from r: the same arithmetic as the loop one
// contact at a time had. Without tangential forces v_t is left at zero (the spins are not gathered).
template <bool Tangential, class Block>
[[gnu::always_inline]] inline contact_lane block_geometry(const Block& b, int c, double dt) {
  const double d = std::sqrt(b.d2[c]);
  const double inv_d = 1.0 / d;  // one division, not three
  contact_lane g;
  g.n[0] = b.rx[c] * inv_d;
  g.n[1] = b.ry[c] * inv_d;
  g.n[2] = b.rz[c] * inv_d;
  g.delta = b.sum[c] - d;
  g.r_i = b.r_i[c];
  g.r_j = b.r_j[c];
  g.r_eff = b.r_eff[c];
  g.m_eff = b.m_eff[c];
  const double ux = b.ux[c], uy = b.uy[c], uz = b.uz[c];
  const double nx = g.n[0], ny = g.n[1], nz = g.n[2];
  const double vn = ux * nx + uy * ny + uz * nz;
  g.v_n = vn;
  if constexpr (Tangential) {
    // v_t = u - v_n n - (R_i w_i + R_j w_j) x n
    const double ax = b.ax[c], ay = b.ay[c], az = b.az[c];
    g.v_t[0] = ux - vn * nx - (ay * nz - az * ny);
    g.v_t[1] = uy - vn * ny - (az * nx - ax * nz);
    g.v_t[2] = uz - vn * nz - (ax * ny - ay * nx);
  } else {
    g.v_t[0] = g.v_t[1] = g.v_t[2] = 0.0;
  }
  g.dt = dt;
  return g;
}

// The vectorised loop over a block: geometry from r, the law, the torque arm. The same
// operations in the same order as one contact at a time, so the same bits on every lane width
// (neither SSE2 nor the AVX2 target has FMA, so GCC contracts nothing into a fused multiply-add;
// an AVX-512 version would need -ffp-contract=off to keep the bits, and gained 0-10 %).
template <lane_contact_law Law>
[[gnu::always_inline]] inline void evaluate_block_lanes(const Law& law, contact_block<Law>& b, double dt) {
  constexpr std::size_t S = Law::lane_state;
  const int m = b.count;
  constexpr bool tangential = has_tangential_forces<Law>();
  for (int c = 0; c < m; ++c) {
    const contact_lane g = block_geometry<tangential>(b, c, dt);
    const double nx = g.n[0], ny = g.n[1], nz = g.n[2];
    double st[S > 0 ? S : 1];
    for (std::size_t s = 0; s < S; ++s) st[s] = b.state[s][c];
    const lane_force out = law.evaluate_lane(g, st);
    for (std::size_t s = 0; s < S; ++s) b.state[s][c] = st[s];
    b.fx[c] = out.force[0];
    b.fy[c] = out.force[1];
    b.fz[c] = out.force[2];
    if constexpr (tangential) {
      const double tx = out.tangential[0], ty = out.tangential[1], tz = out.tangential[2];
      b.cx[c] = ny * tz - nz * ty;
      b.cy[c] = nz * tx - nx * tz;
      b.cz[c] = nx * ty - ny * tx;
    }
    b.energy[c] = out.energy;
  }
}

// Two compilations of the loop: the baseline (SSE2, any x86-64) and AVX2, chosen at run time
// (-march is not used: the binary must run on any x86-64). Bit-identical results.
template <lane_contact_law Law>
void evaluate_block_baseline(const Law& law, contact_block<Law>& b, double dt) {
  const Law local = law;  // a copy the block's stores cannot alias, so its constants stay in registers
  evaluate_block_lanes(local, b, dt);
}

#if defined(__x86_64__) && defined(__GNUC__)
template <lane_contact_law Law>
[[gnu::target("avx2")]] void evaluate_block_avx2(const Law& law, contact_block<Law>& b, double dt) {
  const Law local = law;
  evaluate_block_lanes(local, b, dt);
}

// True when the processor and the operating system support AVX2.
[[nodiscard]] inline bool avx2_available() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#else
[[nodiscard]] inline bool avx2_available() { return false; }
#endif

// A law without a lane form: the same geometry, then its evaluate() one contact at a time.
template <contact_law Law>
void evaluate_block_generic(const Law& law, contact_block<Law>& b, double dt) {
  for (int c = 0; c < b.count; ++c) {
    const contact_lane l = block_geometry<has_tangential_forces<Law>()>(b, c, dt);
    contact_geometry g;
    g.n = vec3(l.n[0], l.n[1], l.n[2]);
    g.delta = l.delta;
    g.r_i = l.r_i;
    g.r_j = l.r_j;
    g.r_eff = l.r_eff;
    g.m_eff = l.m_eff;
    g.v_n = l.v_n;
    g.v_t = vec3(l.v_t[0], l.v_t[1], l.v_t[2]);
    g.dt = dt;
    const contact_force out = law.evaluate(g, b.hist[c]);
    b.fx[c] = out.force.x();
    b.fy[c] = out.force.y();
    b.fz[c] = out.force.z();
    const double tx = out.tangential.x(), ty = out.tangential.y(), tz = out.tangential.z();
    b.cx[c] = l.n[1] * tz - l.n[2] * ty;
    b.cy[c] = l.n[2] * tx - l.n[0] * tz;
    b.cz[c] = l.n[0] * ty - l.n[1] * tx;
    b.energy[c] = out.energy;
  }
}

template <contact_law Law>
void evaluate_block(const Law& law, contact_block<Law>& b, double dt, bool wide) {
  if constexpr (!lane_contact_law<Law>) {
    (void)wide;
    evaluate_block_generic(law, b, dt);
  } else {
#if defined(__x86_64__) && defined(__GNUC__)
    if (wide) {
      evaluate_block_avx2(law, b, dt);
      return;
    }
#else
    (void)wide;
#endif
    evaluate_block_baseline(law, b, dt);
  }
}

}  // namespace edwards
