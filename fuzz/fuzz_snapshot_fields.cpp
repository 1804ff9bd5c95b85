// read_snapshot on valid snapshots damaged field by field (fuzz_fields.hpp).
#include "edwards/io/snapshot.hpp"
#include "edwards/io/trajectory_writer.hpp"
#include "fuzz_fields.hpp"
#include "io_test_support.hpp"

namespace {
std::string template_bytes;
const fuzz_fields::targets& targets() {
  static const fuzz_fields::targets t = [] {
    fuzz_fields::targets r;
    const std::string b = "/particles/all";
    for (const char* e : {"position", "velocity", "angular_velocity", "image", "box/edges", "box/lees_edwards"})
      for (const char* d : {"value", "step", "time"}) r.datasets.push_back(b + "/" + e + "/" + d);
    for (const char* d : {"species", "id", "radius", "mass"}) r.datasets.push_back(b + "/" + d);
    for (const char* d : {"names", "radius", "mass", "inertia"}) r.datasets.push_back(std::string("/parameters/species/") + d);
    r.groups = {"/particles", b, b + "/box", b + "/velocity", b + "/image", b + "/box/edges", b + "/box/lees_edwards", "/parameters",
                "/parameters/species", "/h5md", "/h5md/author"};
    for (const char* a : {"dimension", "boundary", "strain", "shear_rate", "lees_edwards_offset"})
      r.attributes.emplace_back(b + "/box", a);
    for (const char* a : {"seed", "program", "length_unit_m", "code_version", "creation_time"})
      r.attributes.emplace_back("/", a);
    for (const char* a : {"rate", "grains", "new"}) r.attributes.emplace_back("/parameters", a);
    r.attributes.emplace_back("/h5md/author", "name");
    return r;
  }();
  return t;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  double L = 0;
  edwards::particle_state s = edwards::io::test::random_state(6, 1, L);
  edwards::io::run_metadata meta;
  meta.set("rate", 1e-3).set("grains", std::int64_t{6});
  const std::string path = fuzz_scratch_path() + ".template";
  {
    // Two frames, so frame selection and step matching are exercised.
    edwards::io::trajectory_writer w(path, meta);
    w.append(s, edwards::lees_edwards_box(L, 1e-3, 0.3), 10, 1.0);
    s.x(0, 0) += 0.05;
    w.append(s, edwards::lees_edwards_box(L, 1e-3, 0.4), 20, 2.0);
  }
  template_bytes = fuzz_fields::slurp(path);
  std::remove(path.c_str());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider p(data, size);
  const int frame = p.ConsumeIntegralInRange<int>(-2, 2);
  fuzz_fields::damage(template_bytes, p, targets());
  edwards::io::validation_options opt;
  opt.max_grains = 5000;
  try {
    (void)edwards::io::read_snapshot(fuzz_scratch_path(), frame, opt);
  } catch (const edwards::io::io_error&) {
  }
  return 0;
}
