#include "packing_cache.hpp"

#include <chrono>
#include <filesystem>

#include <fmt/core.h>

#include "edwards/io/lammps_data.hpp"

namespace edwards::bench {

void write_data(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                const std::string& comment) {
  io::write_lammps_data(path, s, box, comment);
}

packing load_or_prepare(const packing_recipe& r, const std::string& cache_dir) {
  std::filesystem::create_directories(cache_dir);
  const std::string name = r.fraction > 0.0 ? fmt::format("packing-{}-phi{:.4f}-seed{}.data", r.grains, r.fraction, r.seed)
                                            : fmt::format("packing-{}-p{:.4e}-seed{}.data", r.grains, r.pressure, r.seed);
  const auto path = (std::filesystem::path(cache_dir) / name).string();
  packing out;
  if (std::filesystem::exists(path)) {
    auto loaded = io::read_lammps_data(path);
    out.state = std::move(loaded.state);
    out.box = loaded.box;
    out.report = measure_packing(out.state, out.box, contact_parameters{});
    return out;
  }
  packing_parameters p;
  p.grains = r.grains;
  p.target_pressure = r.pressure;
  p.target_fraction = r.fraction;
  p.seed = r.seed;
  fmt::print(stderr, "bench: preparing {} grains (cached afterwards in {})\n", r.grains, path);
  const auto t0 = std::chrono::steady_clock::now();
  out = prepare_packing(p, [](std::uint64_t step, double phi, double pressure) {
    if (step % 50000 == 0) fmt::print(stderr, "bench:   step {:>8}  phi {:.4f}  pressure {:.4e}\n", step, phi, pressure);
  });
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print(stderr, "bench: prepared in {:.0f} s: phi {:.4f}, pressure {:.4e}, z {:.2f}{}\n", sec,
             out.report.fraction, out.report.pressure, out.report.coordination,
             out.report.converged ? "" : " (NOT converged; used anyway)");
  io::write_lammps_data(path, out.state, out.box,
                               fmt::format("edwards_bench packing, {} grains, phi {:.5f}, pressure {:.5e}", r.grains,
                                           out.report.fraction, out.report.pressure));
  return out;
}

}  // namespace edwards::bench
