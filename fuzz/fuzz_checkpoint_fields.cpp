// read_checkpoint on a valid checkpoint damaged field by field (fuzz_fields.hpp).
#include "edwards/io/checkpoint.hpp"
#include "fuzz_fields.hpp"
#include "io_test_support.hpp"

namespace {
std::string template_bytes;
const fuzz_fields::targets& targets() {
  static const fuzz_fields::targets t = [] {
    fuzz_fields::targets r;
    for (const char* d : {"type", "id", "position", "velocity", "angular_velocity", "force", "torque", "image",
                          "species/names", "species/radius", "species/mass", "species/inertia"})
      r.datasets.push_back(std::string("/state/") + d);
    for (const char* d : {"row_start", "neighbors", "positions_at_build"})
      r.datasets.push_back(std::string("/neighbor_list/") + d);
    r.datasets.push_back("/contacts/history");
    r.datasets.push_back("/blobs/accumulator");
    r.groups = {"/state", "/state/species", "/neighbor_list", "/contacts", "/rng", "/rng/counters", "/blobs",
                "/strings", "/box"};
    for (const char* a : {"checkpoint_format_version", "checkpoint_code_version", "step", "time", "dt", "seed"})
      r.attributes.emplace_back("/", a);
    for (const char* a : {"length", "shear_rate", "strain"}) r.attributes.emplace_back("/box", a);
    for (const char* a : {"skin", "strain_at_build", "length_at_build", "reach_at_build", "builds"})
      r.attributes.emplace_back("/neighbor_list", a);
    r.attributes.emplace_back("/rng", "seed");
    r.attributes.emplace_back("/rng/counters", "langevin");
    r.attributes.emplace_back("/strings", "stage");
    return r;
  }();
  return t;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  double L = 0;
  edwards::io::checkpoint c;
  c.state = edwards::io::test::random_state(6, 2, L);
  c.box = edwards::lees_edwards_box(L, 1e-3, 0.25);
  c.dt = 0.01;
  edwards::neighbor_list list(1.0);
  list.build(c.state.x, c.state.radius, c.box);
  c.neighbors = list.save();
  c.contact_history = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(list.pair_count()), 3, 1e-3);
  c.rng_counters["langevin"] = 7;
  c.blobs["accumulator"] = Eigen::MatrixXd::Identity(2, 3);
  c.strings["stage"] = "anneal";
  const std::string path = fuzz_scratch_path() + ".template";
  edwards::io::write_checkpoint(path, c);
  template_bytes = fuzz_fields::slurp(path);
  std::remove(path.c_str());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider p(data, size);
  fuzz_fields::damage(template_bytes, p, targets());
  edwards::io::validation_options opt;
  opt.max_grains = 5000;
  try {
    (void)edwards::io::read_checkpoint(fuzz_scratch_path(), opt);
  } catch (const edwards::io::io_error&) {
  }
  return 0;
}
