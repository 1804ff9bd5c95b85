#include "edwards/io/snapshot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "edwards/io/trajectory_writer.hpp"
#include "records.hpp"

namespace edwards::io {

void write_snapshot(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                    std::uint64_t step, double time, const run_metadata& meta) {
  const std::string tmp = path + ".tmp";
  {
    trajectory_writer w(tmp, meta);
    w.append(s, box, step, time);
    w.close();
  }
  detail::commit_file(tmp, path);
}

namespace {

std::string particle_group(hid_t f) {
  h5::handle particles = h5::open_group(f, "/particles");
  if (h5::exists(f, "/particles/all")) return "/particles/all";
  const auto names = h5::member_names(particles);
  if (names.size() != 1)
    h5::fail(f, "/particles", fmt::format("no group 'all' and {} particle groups; accepted: 'all' or exactly one group",
                                          names.size()));
  return "/particles/" + names[0];
}

// Frames of a time-dependent element: value [frames, inner...], step and time [frames].
hsize_t element_frames(hid_t f, const std::string& g, const std::vector<long long>& inner, bool integer) {
  std::vector<long long> want{-1};
  want.insert(want.end(), inner.begin(), inner.end());
  const h5::shape v = detail::check_shape(f, g + "/value", want, integer);
  const auto frames = static_cast<long long>(v.dims[0]);
  if (frames == 0) h5::fail(f, g + "/value", "has 0 frames; accepted: at least 1");
  detail::check_shape(f, g + "/step", {frames}, true);
  detail::check_shape(f, g + "/time", {frames}, false);
  return v.dims[0];
}

template <class T>
T read_at(hid_t f, const std::string& path, hsize_t row) {
  h5::handle d = h5::open_dataset(f, path);
  T out{};
  h5::read_rows(d, h5::native_type<T>(), &out, row, 1);
  return out;
}

// The row of element `g` holding `step`: the same index as the position frame when it matches
// (the common case), else found by search. -1 when the element lacks that step.
long long find_step(hid_t f, const std::string& g, hsize_t frames, hsize_t hint, std::int64_t step) {
  if (hint < frames && read_at<std::int64_t>(f, g + "/step", hint) == step) return static_cast<long long>(hint);
  if (frames > 100'000'000) h5::fail(f, g + "/step", fmt::format("{} frames; accepted: at most 1e8", frames));
  std::vector<std::int64_t> steps(frames);
  h5::handle d = h5::open_dataset(f, g + "/step");
  h5::read_rows(d, H5T_NATIVE_INT64, steps.data(), 0, static_cast<hsize_t>(-1));
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (steps[k] == step) return static_cast<long long>(k);
  return -1;
}

template <class M>
void read_frame_into(hid_t f, const std::string& g, hsize_t frame, hid_t mem, M& out) {
  h5::handle d = h5::open_dataset(f, g + "/value");
  h5::read_rows(d, mem, out.data(), frame, 1);
}

// The box edges of one frame: the diagonal and the yz tilt. An H5MD time-dependent element
// (group edges/{step,time,value}, value [frames, 3, 3], rows the edge vectors) is what edwards
// writes; a fixed [3] dataset (no tilt: NaN) is what it wrote before, and is still read.
// Only the yz tilt may be non-zero (flow y, gradient z: the Lees-Edwards offset).
std::pair<std::array<double, 3>, double> read_edges(hid_t f, const std::string& path, hsize_t frame,
                                                    std::int64_t step) {
  h5::handle obj(H5Oopen(f, path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!obj.valid()) h5::fail(f, path, "missing; accepted: the box edges (H5MD time-dependent element)");
  if (H5Iget_type(obj) != H5I_GROUP) {
    const auto e = detail::read_doubles(f, path, 3);
    return {{e[0], e[1], e[2]}, std::numeric_limits<double>::quiet_NaN()};  // no tilt recorded
  }
  const hsize_t frames = element_frames(f, path, {3, 3}, false);
  const long long row = find_step(f, path, frames, frame, step);
  if (row < 0) h5::fail(f, path + "/step", fmt::format("has no entry for step {} (the position frame)", step));
  double m[9];
  h5::handle d = h5::open_dataset(f, path + "/value");
  h5::read_rows(d, H5T_NATIVE_DOUBLE, m, static_cast<hsize_t>(row), 1);
  for (int k = 0; k < 9; ++k) {
    if (k == 0 || k == 4 || k == 8 || k == 7) continue;
    if (m[k] != 0.0)
      h5::fail(f, path + "/value",
               fmt::format("edge vector {} component {} = {} at step {}; accepted: 0 (rows a = (L, 0, 0), b = (0, L, "
                           "0), c = (0, yz, L): only the yz tilt, flow y and gradient z)",
                           k / 3, k % 3, m[k], step));
  }
  if (!std::isfinite(m[7]))
    h5::fail(f, path + "/value", fmt::format("yz tilt {} at step {}; accepted: finite", m[7], step));
  return {{m[0], m[4], m[8]}, m[7]};
}

lees_edwards_box read_box(hid_t f, const std::string& base, hsize_t frame, std::int64_t step) {
  const std::string bp = base + "/box";
  h5::handle box = h5::open_group(f, bp);
  const auto dim = h5::read_attr_int(box, "dimension");
  if (dim != 3) h5::fail(f, bp + "@dimension", fmt::format("value {}; accepted: 3", dim));
  const auto boundary = h5::read_attr_strings(box, "boundary");
  if (boundary.size() != 3)
    h5::fail(f, bp + "@boundary", fmt::format("{} entries; accepted: 3 x \"periodic\"", boundary.size()));
  for (const auto& b : boundary)
    if (b != "periodic") h5::fail(f, bp + "@boundary", "value '" + b + "'; accepted: \"periodic\" in every direction");
  const auto [edges, tilt] = read_edges(f, bp + "/edges", frame, step);
  for (int k = 0; k < 3; ++k)
    if (!(std::isfinite(edges[k]) && edges[k] > 0.0))
      h5::fail(f, bp + "/edges", fmt::format("edge {} = {}; accepted: finite, > 0", k, edges[k]));
  if (std::abs(edges[1] - edges[0]) > 1e-12 * edges[0] || std::abs(edges[2] - edges[0]) > 1e-12 * edges[0])
    h5::fail(f, bp + "/edges", fmt::format("[{}, {}, {}] is not cubic; accepted: three equal edges", edges[0], edges[1],
                                           edges[2]));
  // A file from another program may have only the edges: the tilt is then the offset.
  double length = edges[0], strain = std::isnan(tilt) ? 0.0 : std::fmod(tilt, length) / length, rate = 0.0;
  if (strain < 0.0) strain += 1.0;
  const std::string le = bp + "/lees_edwards";
  if (h5::exists(f, le)) {
    const hsize_t frames = element_frames(f, le, {4}, false);
    const long long row = find_step(f, le, frames, frame, step);
    if (row < 0) h5::fail(f, le + "/step", fmt::format("has no entry for step {}", step));
    double v[4];
    h5::handle d = h5::open_dataset(f, le + "/value");
    h5::read_rows(d, H5T_NATIVE_DOUBLE, v, static_cast<hsize_t>(row), 1);
    length = v[0];
    strain = v[2];
    rate = v[3];
    if (!(std::isfinite(length) && length > 0.0))
      h5::fail(f, le + "/value", fmt::format("length {} at step {}; accepted: finite, > 0", length, step));
    // (Only in the element layout: the old fixed edges described the latest frame alone.)
    if (!std::isnan(tilt) && std::abs(length - edges[0]) > 1e-12 * length)
      h5::fail(f, le + "/value", fmt::format("length {} at step {} but box/edges has {}; accepted: the same", length,
                                             step, edges[0]));
    // The tilt is the offset up to whole periods (yz_tilt maps it into [-L/2, L/2]).
    double apart = std::fmod(std::abs(tilt - v[1]), length);
    apart = std::min(apart, length - apart);
    if (!std::isnan(tilt) && std::isfinite(v[1]) && !(apart <= 1e-9 * length))
      h5::fail(f, bp + "/edges/value", fmt::format("yz tilt {} at step {} but the Lees-Edwards offset is {}; accepted: "
                                                   "the offset, modulo L = {}",
                                                   tilt, step, v[1], length));
  } else {
    if (h5::has_attr(box, "strain")) strain = h5::read_attr_double(box, "strain");
    if (h5::has_attr(box, "shear_rate")) rate = h5::read_attr_double(box, "shear_rate");
  }
  if (!std::isfinite(strain)) h5::fail(f, bp + " strain", fmt::format("value {}; accepted: finite", strain));
  if (!std::isfinite(rate)) h5::fail(f, bp + " shear_rate", fmt::format("value {}; accepted: finite", rate));
  return lees_edwards_box(length, rate, strain);
}

}  // namespace

loaded_packing read_snapshot(const std::string& path, int frame, const validation_options& opt) {
  h5::handle f = h5::open_file(path);
  const std::string base = particle_group(f);
  const std::string pos = base + "/position";
  const h5::shape pv = detail::check_shape(f, pos + "/value", {-1, -1, 3}, false);
  const hsize_t frames = element_frames(f, pos, {static_cast<long long>(pv.dims[1]), 3}, false);
  const hsize_t n = pv.dims[1];
  if (n == 0 || n > opt.max_grains)
    h5::fail(f, pos + "/value", fmt::format("N = {} grains; accepted: 1 .. {}", n, opt.max_grains));
  if (frame < -1 || (frame >= 0 && static_cast<hsize_t>(frame) >= frames))
    h5::fail(f, pos + "/value", fmt::format("frame {} requested; accepted: 0 .. {} or -1 (last)", frame, frames - 1));
  const hsize_t row = frame < 0 ? frames - 1 : static_cast<hsize_t>(frame);
  const auto ni = static_cast<Eigen::Index>(n);

  loaded_packing out;
  const std::int64_t step = read_at<std::int64_t>(f, pos + "/step", row);
  if (step < 0) h5::fail(f, pos + "/step", fmt::format("value {}; accepted: >= 0", step));
  out.step = static_cast<std::uint64_t>(step);
  out.time = read_at<double>(f, pos + "/time", row);
  if (!std::isfinite(out.time)) h5::fail(f, pos + "/time", fmt::format("value {}; accepted: finite", out.time));

  particle_state& s = out.state;
  s.species_table = detail::read_species(f, "/parameters/species");
  const auto types = detail::read_int32s(f, base + "/species", n);
  s.type.assign(types.begin(), types.end());
  for (std::size_t i = 0; i < s.type.size(); ++i)
    if (s.type[i] < 0 || static_cast<std::size_t>(s.type[i]) >= s.species_table.size())
      h5::fail(f, fmt::format("{}/species[{}]", base, i),
               fmt::format("value {}; accepted: 0 .. {} (rows of /parameters/species)", s.type[i],
                           s.species_table.size() - 1));
  s.id = detail::read_int64s(f, base + "/id", n);
  s.refresh_per_grain();
  const auto radius = detail::read_doubles(f, base + "/radius", n);
  const auto mass = detail::read_doubles(f, base + "/mass", n);
  s.radius = Eigen::Map<const Eigen::ArrayXd>(radius.data(), ni);
  s.mass = Eigen::Map<const Eigen::ArrayXd>(mass.data(), ni);

  s.x.resize(3, ni);
  read_frame_into(f, pos, row, H5T_NATIVE_DOUBLE, s.x);
  s.v = coords::Zero(3, ni);
  s.w = coords::Zero(3, ni);
  s.image = images::Zero(3, ni);
  s.f = coords::Zero(3, ni);
  s.torque = coords::Zero(3, ni);
  // Elements other than position are optional; when present they must hold this frame's step.
  auto optional_element = [&](const char* name, hid_t mem, auto& target, bool integer) {
    const std::string g = base + "/" + name;
    if (!h5::exists(f, g)) return;
    const hsize_t fr = element_frames(f, g, {static_cast<long long>(n), 3}, integer);
    const long long r = find_step(f, g, fr, row, step);
    if (r < 0) h5::fail(f, g + "/step", fmt::format("has no entry for step {} (the position frame)", step));
    read_frame_into(f, g, static_cast<hsize_t>(r), mem, target);
  };
  optional_element("velocity", H5T_NATIVE_DOUBLE, s.v, false);
  optional_element("angular_velocity", H5T_NATIVE_DOUBLE, s.w, false);
  optional_element("image", H5T_NATIVE_INT, s.image, true);

  out.box = read_box(f, base, row, step);
  out.meta = detail::read_metadata(f);
  validate_packing(s, out.box, path, opt);
  return out;
}

int snapshot_frames(const std::string& path) {
  h5::handle f = h5::open_file(path);
  const std::string base = particle_group(f);
  const h5::shape pv = detail::check_shape(f, base + "/position/value", {-1, -1, 3}, false);
  return static_cast<int>(pv.dims[0]);
}

}  // namespace edwards::io
