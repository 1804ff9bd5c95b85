#include "edwards/ensembles/auxiliary_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "edwards/ensembles/pair_jacobian.hpp"
#include "edwards/forces/contact_block.hpp"
#include "edwards/geometry/image_shifts.hpp"

namespace edwards {

namespace {
void require(bool ok, const std::string& field, double value, const std::string& range) {
  if (!ok)
    throw std::invalid_argument("auxiliary_field: " + field + " = " + std::to_string(value) +
                                " is out of range; accepted: " + range);
}

// Pass 1 in blocks, as the sheared engine's contact loop (forces/contact_block.hpp): the listed
// pairs' separations are found one by one and the touching ones written to a block; the block's
// Hertz law runs as one loop on plain doubles, which GCC vectorises (the divisions and square
// roots of neighbouring contacts overlap instead of waiting on each other); the results are then
// added to the grains in list order. Per contact the same operations in the same order as one
// contact at a time, and the same summation order, so the same bits on every lane width.
constexpr int block_size = 64;

struct touching_block {
  int count = 0;
  std::int32_t i[block_size], j[block_size];
  double rx[block_size], ry[block_size], rz[block_size], d2[block_size], sum[block_size], rr[block_size];  // in
  double ux[block_size], uy[block_size], uz[block_size], force[block_size], stiffness[block_size],        // out
      energy[block_size], f_over_d[block_size];
};

[[gnu::always_inline]] inline void hertz_lanes(double k_n, touching_block& b) {
  for (int c = 0; c < b.count; ++c) {
    const double d = std::sqrt(b.d2[c]);
    b.ux[c] = b.rx[c] / d;
    b.uy[c] = b.ry[c] / d;
    b.uz[c] = b.rz[c] / d;
    // hertz_normal::evaluate(sum - d, r_i r_j / sum), written out on plain doubles.
    const double delta = b.sum[c] - d;
    const double a = std::sqrt(b.rr[c] / b.sum[c] * delta);
    const double force = k_n * a * delta;
    b.force[c] = force;
    b.stiffness[c] = 1.5 * k_n * a;
    b.energy[c] = 0.4 * force * delta;
    b.f_over_d[c] = force / d;
  }
}

void hertz_baseline(double k_n, touching_block& b) { hertz_lanes(k_n, b); }
#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx2")]] void hertz_avx2(double k_n, touching_block& b) { hertz_lanes(k_n, b); }
#else
void hertz_avx2(double k_n, touching_block& b) { hertz_lanes(k_n, b); }
#endif
}  // namespace

auxiliary_field::auxiliary_field(hertz_normal law, double skin, double unbalanced_tolerance)
    : law_(law), list_(skin), tolerance_(unbalanced_tolerance), wide_(avx2_available()) {
  require(law.k_n > 0.0 && std::isfinite(law.k_n), "k_n", law.k_n, "finite, > 0");
  require(skin > 0.0 && std::isfinite(skin), "skin", skin, "finite, > 0");
  set_unbalanced_tolerance(unbalanced_tolerance);
}

auxiliary_field auxiliary_field::from_material(double shear_modulus, double poisson_ratio, double skin) {
  require(shear_modulus > 0.0, "shear_modulus", shear_modulus, "> 0");
  require(poisson_ratio > -1.0 && poisson_ratio < 0.5, "poisson_ratio", poisson_ratio, "(-1, 0.5)");
  return auxiliary_field(hertz_normal::from_material(shear_modulus, poisson_ratio), skin);
}

void auxiliary_field::set_weights(double energy_weight, double block_weight) {
  require(energy_weight >= 0.0 && std::isfinite(energy_weight), "energy_weight", energy_weight, "finite, >= 0");
  require(block_weight >= 0.0 && std::isfinite(block_weight), "block_weight", block_weight, "finite, >= 0");
  w_e_ = energy_weight;
  w_b_ = block_weight;
}

void auxiliary_field::set_unbalanced_tolerance(double tolerance) {
  require(tolerance > 0.0 && std::isfinite(tolerance), "unbalanced_tolerance", tolerance, "finite, > 0");
  tolerance_ = tolerance;
}

void auxiliary_field::set_wide_lanes(bool wide) { wide_ = wide && avx2_available(); }

double auxiliary_field::max_force_ratio() const {
  return mean_force_ > 0.0 ? max_grain_force_ / mean_force_ : 0.0;
}

double auxiliary_field::curvature_bound(double energy_weight, double block_weight) const {
  return energy_weight * kappa_ + block_weight * gauss_newton_bound_;
}

force_totals auxiliary_field::accumulate(particle_state& s, const lees_edwards_box& box, double /*dt*/,
                                         std::uint64_t /*step*/) {
  compute(s, box);
  const auto n = s.n();
  for (Eigen::Index a = 0; a < n; ++a) s.f.col(a) += w_e_ * grain_force_.col(a) + w_b_ * block_force_.col(a);
  return totals_;
}

force_totals auxiliary_field::evaluate(const particle_state& s, const lees_edwards_box& box) {
  compute(s, box);
  return totals_;
}

force_totals auxiliary_field::evaluate_energy(const particle_state& s, const lees_edwards_box& box) {
  compute(s, box, false);
  return totals_;
}

force_totals auxiliary_field::evaluate_descent(const particle_state& s, const lees_edwards_box& box) {
  compute(s, box, false, false);
  return totals_;
}

void auxiliary_field::compute(const particle_state& s, const lees_edwards_box& box, bool block_gradient, bool records) {
  const auto n = s.n();
  const auto nu = static_cast<std::size_t>(n);
  list_.update(s.x, s.radius, box, moved_);
  if (grain_force_.cols() != n) {
    grain_force_.resize(3, n);
    block_force_.resize(3, n);
    stiffness_sum_.resize(n);
    column_bound_.resize(n);
    inv_sqrt_mass_.resize(n);
  }
  grain_force_.setZero();
  block_force_.setZero();
  if (records) {
    inv_sqrt_mass_ = s.mass.rsqrt();
    stiffness_sum_.setZero();
    column_bound_.setZero();
    z_.assign(nu, 0);
  } else {
    z_.clear();
  }
  contacts_.clear();
  totals_ = force_totals{};

  // Pass 1: contacts, F_a, E, the virial and the curvature bound.
  const std::int32_t* nbr = list_.neighbors().data();
  const std::int32_t* start = list_.row_start().data();
  const std::uint8_t* code = list_.image_codes().data();
  const bool codes_valid = list_.images_fixed() && moved_.size() == nu;
  const image_shifts shifts(box);
  const double* x = s.x.data();
  const double* radius = s.radius.data();
  double* force = grain_force_.data();
  double force_sum = 0.0;
  std::size_t touching = 0;
  touching_block b;
  double energy = 0.0;
  const auto add_block = [&] {
    (wide_ ? hertz_avx2 : hertz_baseline)(law_.k_n, b);
    // Local copies of the running sums, so that they stay in registers (the stores to the forces
    // could otherwise alias them); the same additions in the same order.
    double e = energy, f_sum = force_sum;
    for (int c = 0; c < b.count; ++c) {
      const Eigen::Index i = b.i[c], j = b.j[c];
      const double fx = b.force[c] * b.ux[c], fy = b.force[c] * b.uy[c], fz = b.force[c] * b.uz[c];
      double* fi = force + 3 * i;
      double* fj = force + 3 * j;
      fi[0] += fx;
      fi[1] += fy;
      fi[2] += fz;
      fj[0] -= fx;
      fj[1] -= fy;
      fj[2] -= fz;
      e += b.energy[c];
      f_sum += b.force[c];
      if (!records) continue;
      const vec3 r(b.rx[c], b.ry[c], b.rz[c]), unit(b.ux[c], b.uy[c], b.uz[c]);
      totals_.virial.noalias() += r * vec3(fx, fy, fz).transpose();
      contacts_.push_back({b.i[c], b.j[c], unit, b.force[c], b.stiffness[c], b.f_over_d[c]});
      // Curvature bounds (header): s = |pair block| enters the diagonal blocks of i and j and
      // the off-diagonal block (i, j) of K.
      const double block = std::max(b.stiffness[c], b.f_over_d[c]);
      stiffness_sum_[i] += block;
      stiffness_sum_[j] += block;
      column_bound_[i] += block * inv_sqrt_mass_[j];
      column_bound_[j] += block * inv_sqrt_mass_[i];
      ++z_[static_cast<std::size_t>(i)];
      ++z_[static_cast<std::size_t>(j)];
    }
    energy = e;
    force_sum = f_sum;
    touching += static_cast<std::size_t>(b.count);
    b.count = 0;
  };
  // Every listed pair is written to the block's next slot, which advances only when the pair
  // touches: no branch on contact, which a packing's neighbours take about half the time. The
  // count is kept in a register (b's int arrays could alias it) and stored for the flush.
  int count = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* xi = x + 3 * i;
    const double ri = radius[i];
    const bool i_fixed = codes_valid && !moved_[static_cast<std::size_t>(i)];
    const auto row_end = start[i + 1];
    for (auto k = start[i]; k < row_end; ++k) {
      const std::int32_t j = nbr[k];
      const double* xj = x + 3 * j;
      double r[3] = {xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]};
      shifts.separate(box, i_fixed && !moved_[static_cast<std::size_t>(j)], code[k], r);
      const double rj = radius[j];
      const double sum = ri + rj;
      const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
      const int c = count;
      b.i[c] = static_cast<std::int32_t>(i);
      b.j[c] = j;
      b.rx[c] = r[0];
      b.ry[c] = r[1];
      b.rz[c] = r[2];
      b.d2[c] = d2;
      b.sum[c] = sum;
      b.rr[c] = ri * rj;
      count = c + static_cast<int>(!(d2 >= sum * sum));
      if (count == block_size) {
        b.count = count;
        add_block();
        count = 0;
      }
    }
  }
  b.count = count;
  add_block();
  totals_.energy = energy;
  totals_.contacts = touching;
  // kappa: Gershgorin on M^-1/2 K M^-1/2, rows S_a / m_a + sum_b s_ab / sqrt(m_a m_b).
  // B = M^-1/2 K: ||B||_inf = max_a 2 S_a / sqrt(m_a), ||B||_1 = max_a (S_a / sqrt(m_a) + sum_b s_ab / sqrt(m_b)).
  kappa_ = 0.0;
  double b_inf = 0.0, b_one = 0.0;
  for (Eigen::Index a = 0; records && a < n; ++a) {
    kappa_ = std::max(kappa_, inv_sqrt_mass_[a] * (stiffness_sum_[a] * inv_sqrt_mass_[a] + column_bound_[a]));
    b_inf = std::max(b_inf, 2.0 * stiffness_sum_[a] * inv_sqrt_mass_[a]);
    b_one = std::max(b_one, stiffness_sum_[a] * inv_sqrt_mass_[a] + column_bound_[a]);
  }
  gauss_newton_bound_ = 2.0 * b_inf * b_one;

  // Pass 2: -grad E_block = -2 sum_b J_ab (F_a - F_b), antisymmetric per pair.
  if (block_gradient && records)
    for (const auto& c : contacts_) {
      const vec3 u = grain_force_.col(c.i) - grain_force_.col(c.j);
      const vec3 ju = 2.0 * apply_pair_jacobian(c.n, c.stiffness, c.force_over_distance, u);
      block_force_.col(c.i) -= ju;
      block_force_.col(c.j) += ju;
    }

  // Diagnostics of force balance (a loop, not a temporary: no allocation per step).
  mean_force_ = touching == 0 ? 0.0 : force_sum / static_cast<double>(touching);
  const double limit = tolerance_ * mean_force_;
  double max2 = 0.0;
  Eigen::Index unbalanced = 0;
  e_block_ = 0.0;
  for (Eigen::Index a = 0; a < n; ++a) {
    const double f2 = grain_force_.col(a).squaredNorm();
    e_block_ += f2;
    max2 = std::max(max2, f2);
    if (f2 > limit * limit) ++unbalanced;
  }
  max_grain_force_ = std::sqrt(max2);
  unbalanced_fraction_ = (n == 0 || touching == 0) ? 0.0 : static_cast<double>(unbalanced) / static_cast<double>(n);
}

}  // namespace edwards
