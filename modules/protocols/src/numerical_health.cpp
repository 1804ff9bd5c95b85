#include "edwards/protocols/numerical_health.hpp"

#include <cmath>

#include <fmt/format.h>

#include "edwards/observables/coordination.hpp"
#include "edwards/protocols/parameters.hpp"

namespace edwards {

void health_limits::validate() const {
  require_range("health.kinetic_factor", kinetic_factor, kinetic_factor > 0.0, "> 0 (infinity: no bound)");
  require_range("health.max_overlap_fraction", max_overlap_fraction, max_overlap_fraction > 0.0,
                "> 0 (infinity: no bound)");
}

health_monitor::health_monitor(health_limits limits, double energy_scale, std::string label)
    : limits_(limits), energy_scale_(energy_scale), label_(std::move(label)) {
  limits_.validate();
}

void health_monitor::set_last_checkpoint(const std::string& path, std::uint64_t step) {
  checkpoint_ = path;
  checkpoint_step_ = step;
}

void health_monitor::fail(std::uint64_t step, const lees_edwards_box& box, const std::string& what) const {
  const std::string kept =
      checkpoint_.empty() ? std::string("no checkpoint was written yet")
                          : fmt::format("the last good checkpoint is {} (step {})", checkpoint_, checkpoint_step_);
  throw numerical_failure(fmt::format("{}: numerical failure at step {} (strain {:.6g}): {}; the run is stopped, {} "
                                      "and the output file holds the results up to it (a smaller --dt, or the input "
                                      "packing, is the usual cause)",
                                      label_, step, box.strain(), what, kept));
}

namespace {

std::string grain(const particle_state& s, Eigen::Index i) {
  const auto t = static_cast<std::size_t>(s.type[static_cast<std::size_t>(i)]);
  return fmt::format("grain id {} (index {}, species {})", s.id[static_cast<std::size_t>(i)], i,
                     t < s.species_table.size() ? s.species_table[t].name : std::string("?"));
}

std::string vec(const coords& m, Eigen::Index i) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", m(0, i), m(1, i), m(2, i)); }

}  // namespace

void health_monitor::full_check(const particle_state& s, const lees_edwards_box& box, const force_totals& t,
                                std::uint64_t step) const {
  const std::pair<const char*, const coords*> fields[] = {
      {"position", &s.x}, {"velocity", &s.v}, {"angular velocity", &s.w}, {"force", &s.f}, {"torque", &s.torque}};
  for (const auto& [name, m] : fields)
    for (Eigen::Index i = 0; i < s.n(); ++i)
      if (!m->col(i).allFinite()) fail(step, box, fmt::format("{} has {} {}, not finite", grain(s, i), name, vec(*m, i)));
  if (!(std::isfinite(t.energy) && t.virial.allFinite()))
    fail(step, box, fmt::format("the force totals are not finite (elastic energy {})", t.energy));

  if (energy_scale_ > 0.0 && std::isfinite(limits_.kinetic_factor)) {
    double kinetic = 0.0, largest = -1.0;
    Eigen::Index worst = 0;
    for (Eigen::Index i = 0; i < s.n(); ++i) {
      vec3 v = s.v.col(i);
      v.y() -= box.streaming_velocity(s.x(2, i));
      const double k = 0.5 * s.mass[i] * v.squaredNorm() + 0.5 * s.inertia[i] * s.w.col(i).squaredNorm();
      kinetic += k;
      if (k > largest) {
        largest = k;
        worst = i;
      }
    }
    const double bound = limits_.kinetic_factor * energy_scale_;
    if (kinetic > bound)
      fail(step, box, fmt::format("runaway kinetic energy {:.4g} (streaming profile removed, rotations included) > "
                                  "{:g} x the starting elastic energy {:.4g}; the fastest is {} with velocity {}",
                                  kinetic, limits_.kinetic_factor, energy_scale_, grain(s, worst), vec(s.v, worst)));
  }

  if (std::isfinite(limits_.max_overlap_fraction)) {
    double worst = 0.0;
    contact_pair where{};
    double delta_at = 0.0;
    for (const auto& c : contact_pairs(s, box)) {
      const double d = box.minimum_image(vec3(s.x.col(c.i) - s.x.col(c.j))).norm();
      const double delta = s.radius[c.i] + s.radius[c.j] - d;
      const double fraction = delta / std::min(s.radius[c.i], s.radius[c.j]);
      if (fraction > worst) {
        worst = fraction;
        where = c;
        delta_at = delta;
      }
    }
    if (worst > limits_.max_overlap_fraction)
      fail(step, box, fmt::format("overlap {:.4g} = {:.3g} of the smaller radius between {} and {} exceeds the bound "
                                  "{:g}",
                                  delta_at, worst, grain(s, where.i), grain(s, where.j), limits_.max_overlap_fraction));
  }
}

}  // namespace edwards
