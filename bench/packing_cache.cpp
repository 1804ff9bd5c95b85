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

packing_recipe recipe_for(int total, int max_prepared) {
  packing_recipe r;
  r.grains = total;
  for (int c = 2; total > max_prepared && c * c * c <= total; ++c)
    if (total % (c * c * c) == 0 && total / (c * c * c) <= max_prepared) {
      r.grains = total / (c * c * c);
      r.replicas = c;
      break;
    }
  return r;
}

packing replicate(const packing& p, int c) {
  if (c == 1) return p;
  const auto n = p.state.n();
  std::vector<int> types;
  for (int k = 0; k < c * c * c; ++k) types.insert(types.end(), p.state.type.begin(), p.state.type.end());
  packing out;
  out.state.species_table = p.state.species_table;
  out.state.resize(types);
  const double l = p.box.length();
  Eigen::Index at = 0;
  for (int a = 0; a < c; ++a)
    for (int b = 0; b < c; ++b)
      for (int e = 0; e < c; ++e)
        for (Eigen::Index i = 0; i < n; ++i) out.state.x.col(at++) = p.state.x.col(i) + l * vec3(a, b, e);
  out.box = lees_edwards_box(c * l);
  out.report = measure_packing(out.state, out.box, contact_parameters{});
  out.report.converged = p.report.converged;
  return out;
}

packing load_or_prepare(const packing_recipe& r, const std::string& cache_dir) {
  std::filesystem::create_directories(cache_dir);
  const std::string base = r.fraction > 0.0 ? fmt::format("packing-{}-phi{:.4f}-seed{}", r.grains, r.fraction, r.seed)
                                            : fmt::format("packing-{}-p{:.4e}-seed{}", r.grains, r.pressure, r.seed);
  const std::string name = r.replicas > 1 ? fmt::format("{}-x{}.data", base, r.replicas) : base + ".data";
  const auto path = (std::filesystem::path(cache_dir) / name).string();
  packing out;
  if (std::filesystem::exists(path)) {
    auto loaded = io::read_lammps_data(path);
    out.state = std::move(loaded.state);
    out.box = loaded.box;
    out.report = measure_packing(out.state, out.box, contact_parameters{});
    return out;
  }
  if (r.replicas > 1) {
    packing_recipe single = r;
    single.replicas = 1;
    out = replicate(load_or_prepare(single, cache_dir), r.replicas);
    io::write_lammps_data(path, out.state, out.box,
                          fmt::format("edwards_bench packing, {} grains ({} replicated {}^3), phi {:.5f}, pressure {:.5e}",
                                      out.state.size(), r.grains, r.replicas, out.report.fraction, out.report.pressure));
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
