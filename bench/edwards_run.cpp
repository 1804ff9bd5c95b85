#include "edwards_run.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/dynamics/dem_dynamics.hpp"
#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "edwards/forces/pair_force_field.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "edwards/observables/coordination.hpp"
#include "edwards/observables/energy.hpp"
#include "edwards/observables/kinetic_temperature.hpp"
#include "edwards/observables/observable_set.hpp"
#include "edwards/observables/pressure_tensor.hpp"
#include "edwards/observables/velocity_profile.hpp"

namespace edwards::bench {

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t fingerprint(const particle_state& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const coords* c : {&s.x, &s.v, &s.w}) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(c->data());
    for (Eigen::Index k = 0; k < c->size() * static_cast<Eigen::Index>(sizeof(double)); ++k)
      h = (h ^ bytes[k]) * 1099511628211ULL;
  }
  return h;
}

// What `edwards shear` samples by default (protocols/src/shear.cpp, make_observables).
observable_set shear_observables() {
  observable_set obs;
  obs.add(energy{});
  obs.add(pressure_tensor{});
  obs.add(kinetic_temperature{});
  obs.add(coordination{});
  obs.add(velocity_profile{10});
  return obs;
}

template <class Dynamics>
void profile_extras(const Dynamics& md, const std::string& dir, phase_profile& p) {
  auto obs = shear_observables();
  observation o{md.state(), md.box(), &md.totals(), md.step_count(), md.time()};
  o.contact_numbers = &md.field().contact_numbers();
  o.contact_list = &md.field().list();  // as protocols/sheared_system.hpp observe()
  const int samples = 5;
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < samples; ++k) obs.sample(o);
  p.sample = seconds_since(t0) / samples;
  std::filesystem::create_directories(dir);
  const auto path = (std::filesystem::path(dir) / "profile-frames.h5").string();
  const int frames = 2;
  {
    io::trajectory_writer w(path, io::run_metadata{});
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < frames; ++k) w.append(md.state(), md.box(), md.step_count() + static_cast<std::uint64_t>(k), md.time());
    w.close();
    p.frame = seconds_since(t0) / frames;
  }
  std::filesystem::remove(path);
}

}  // namespace

double resident_bytes() {
  std::ifstream in("/proc/self/statm");
  double size = 0.0, resident = 0.0;
  in >> size >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// The decks' physics: hertz/material E = 2.4, nu = 0.2 (G = 1), viscoelastic eta_n = 0.5,
// tangential damping ratio 1.0, Mindlin + Coulomb mu. The shear starts from the linear profile.
edwards_timing run_edwards(const packing& pk, const shear_config& c, long steps, unsigned threads,
                           const std::string& profile_dir) {
  contact_parameters cp;
  cp.friction = c.mu;
  cp.damping = "viscoelastic";
  cp.eta_n = 0.5;
  cp.tangential_ratio = 1.0;
  return with_contact_law(cp, [&](auto law) {
    using field_t = pair_force_field<decltype(law)>;
    const double rss0 = resident_bytes();
    const lees_edwards_box box(pk.box.length(), c.rate, 0.0);
    particle_state s = pk.state;
    for (Eigen::Index i = 0; i < s.n(); ++i) s.v(1, i) = box.streaming_velocity(s.x(2, i));
    field_t field(law, c.skin);
    field.set_threads(threads);
    dem_dynamics<field_t> md(std::move(s), box, std::move(field), c.dt);
    const auto builds0 = md.field().list().build_count();
    const auto phases0 = md.field().phases();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = process_cpu_seconds();
    for (long k = 0; k < steps; ++k) md.step();
    edwards_timing out;
    out.cpu_seconds = process_cpu_seconds() - c0;
    out.seconds = seconds_since(t0);
    out.bytes_per_grain = (resident_bytes() - rss0) / static_cast<double>(md.state().size());
    const double n = static_cast<double>(md.state().size());
    const double per = 1.0 / static_cast<double>(std::max(1L, steps));
    out.contacts_per_grain = 2.0 * static_cast<double>(md.totals().contacts) / n;
    out.pairs_per_grain = static_cast<double>(md.field().list().pair_count()) / n;
    out.builds = md.field().list().build_count() - builds0;
    out.fingerprint = fingerprint(md.state());
    out.per_step.pairs = (md.field().phases().pairs - phases0.pairs) * per;
    out.per_step.list = (md.field().phases().list - phases0.list) * per;
    out.per_step.integrator = out.seconds * per - out.per_step.pairs - out.per_step.list;
    if (!profile_dir.empty()) profile_extras(md, profile_dir, out.per_step);
    return out;
  });
}

double auxiliary_seconds_per_step(const packing& pk, double skin, long steps) {
  auxiliary_langevin_parameters p;
  p.dt_safety = 0.0;  // the cost of one step at the requested dt; no clamp
  auxiliary_langevin md(pk.state, lees_edwards_box(pk.box.length()), auxiliary_field::from_material(1.0, 0.2, skin), p);
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) md.step();
  return seconds_since(t0) / static_cast<double>(std::max(1L, steps));
}

}  // namespace edwards::bench
