#include "edwards/io/checkpoint.hpp"

#include <cmath>

#include <fmt/format.h>

#include "edwards/io/io_error.hpp"
#include "records.hpp"

namespace edwards::io {

namespace {

using row_major_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void write_matrix(hid_t f, const std::string& path, const Eigen::MatrixXd& m) {
  const row_major_matrix r = m;
  h5::write_dataset(f, path, r.data(), {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())});
}

Eigen::MatrixXd read_matrix(hid_t f, const std::string& path, long long rows, long long cols) {
  const h5::shape s = detail::check_shape(f, path, {rows, cols}, false);
  if (s.elements() > (hsize_t{1} << 31)) h5::fail(f, path, "shape " + detail::shape_string(s.dims) + " is too large");
  row_major_matrix m(static_cast<Eigen::Index>(s.dims[0]), static_cast<Eigen::Index>(s.dims[1]));
  h5::handle d = h5::open_dataset(f, path);
  h5::read_rows(d, H5T_NATIVE_DOUBLE, m.data(), 0, static_cast<hsize_t>(-1));
  return m;
}

void check_name(const std::string& what, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name == ".")
    throw std::invalid_argument("write_checkpoint: " + what + " name '" + name + "'; accepted: non-empty, without '/'");
}

void require_finite(hid_t f, const std::string& field, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        h5::fail(f, fmt::format("{}[{}][{}]", field, i, j), fmt::format("value {} is not finite", m(i, j)));
}

}  // namespace

void write_checkpoint(const std::string& path, const checkpoint& c) {
  const auto n = c.state.n();
  const auto& s = c.state;
  if (s.x.cols() != n || s.v.cols() != n || s.w.cols() != n || s.f.cols() != n || s.torque.cols() != n ||
      s.image.cols() != n || static_cast<Eigen::Index>(s.id.size()) != n)
    throw std::invalid_argument(fmt::format("write_checkpoint: per-grain arrays differ in length from N = {}", n));
  if (c.contact_history.rows() != 0 && c.contact_history.cols() != 3)
    throw std::invalid_argument(fmt::format("write_checkpoint: contact_history is {} x {}; accepted: pairs x 3",
                                            c.contact_history.rows(), c.contact_history.cols()));
  for (const auto& [k, v] : c.rng_counters) check_name("rng counter", k);
  for (const auto& [k, v] : c.blobs) check_name("blob", k);
  for (const auto& [k, v] : c.strings) check_name("string", k);

  const std::string tmp = path + ".tmp";
  {
    h5::handle f = h5::create_file(tmp);
    detail::write_metadata(f, c.meta);
    h5::write_attr(f, "checkpoint_format_version", c.format_version);
    h5::write_attr(f, "checkpoint_code_version", c.code_version);
    h5::write_attr(f, "step", c.step);
    h5::write_attr(f, "time", c.time);
    h5::write_attr(f, "dt", c.dt);

    h5::handle box = h5::require_group(f, "/box");
    h5::write_attr(box, "length", c.box.length());
    h5::write_attr(box, "shear_rate", c.box.shear_rate());
    h5::write_attr(box, "strain", c.box.strain());

    detail::write_species(f, "/state/species", s.species_table);
    const std::vector<std::int32_t> type(s.type.begin(), s.type.end());
    h5::write_dataset(f, "/state/type", type.data(), {type.size()});
    h5::write_dataset(f, "/state/id", s.id.data(), {s.id.size()});
    detail::write_coords(f, "/state/position", s.x);
    detail::write_coords(f, "/state/velocity", s.v);
    detail::write_coords(f, "/state/angular_velocity", s.w);
    detail::write_coords(f, "/state/force", s.f);
    detail::write_coords(f, "/state/torque", s.torque);
    detail::write_images(f, "/state/image", s.image);

    const auto& nl = c.neighbors;
    h5::handle g = h5::require_group(f, "/neighbor_list");
    h5::write_attr(g, "skin", nl.skin);
    h5::write_attr(g, "strain_at_build", nl.strain_at_build);
    h5::write_attr(g, "length_at_build", nl.length_at_build);
    h5::write_attr(g, "reach_at_build", nl.reach_at_build);
    h5::write_attr(g, "builds", nl.builds);
    h5::write_dataset(f, "/neighbor_list/row_start", nl.row_start.data(), {nl.row_start.size()});
    h5::write_dataset(f, "/neighbor_list/neighbors", nl.neighbors.data(), {nl.neighbors.size()});
    detail::write_coords(f, "/neighbor_list/positions_at_build", nl.positions_at_build);
    write_matrix(f, "/contacts/history",
                 c.contact_history.rows() == 0 ? Eigen::MatrixXd(0, 3) : c.contact_history);

    h5::handle rng = h5::require_group(f, "/rng");
    h5::write_attr(rng, "seed", c.seed);
    h5::handle counters = h5::require_group(f, "/rng/counters");
    for (const auto& [k, v] : c.rng_counters) h5::write_attr(counters, k, v);
    h5::require_group(f, "/blobs");
    for (const auto& [k, m] : c.blobs) write_matrix(f, "/blobs/" + k, m);
    h5::handle strings = h5::require_group(f, "/strings");
    for (const auto& [k, v] : c.strings) h5::write_attr(strings, k, v);

    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0 || !f.close())
      throw io_error(tmp, "file", "flush or close failed: " + h5::last_error());
  }
  detail::commit_file(tmp, path);
}

checkpoint read_checkpoint(const std::string& path, const validation_options& opt) {
  h5::handle f = h5::open_file(path);
  checkpoint c;
  if (!h5::has_attr(f, "checkpoint_format_version"))
    h5::fail(f, "/@checkpoint_format_version", "missing: not an edwards checkpoint");
  const auto version = h5::read_attr_int(f, "checkpoint_format_version");
  if (version != checkpoint::current_format_version)
    h5::fail(f, "/@checkpoint_format_version",
             fmt::format("format version {}; this build reads format version {} only (written by code version '{}')",
                         version, checkpoint::current_format_version,
                         h5::has_attr(f, "checkpoint_code_version") ? h5::read_attr_string(f, "checkpoint_code_version")
                                                                    : std::string("unknown")));
  c.format_version = static_cast<int>(version);
  c.code_version = h5::read_attr_string(f, "checkpoint_code_version");
  c.step = h5::read_attr_uint(f, "step");
  c.time = h5::read_attr_double(f, "time");
  c.dt = h5::read_attr_double(f, "dt");
  if (!std::isfinite(c.time)) h5::fail(f, "/@time", fmt::format("value {}; accepted: finite", c.time));
  if (!(std::isfinite(c.dt) && c.dt >= 0.0)) h5::fail(f, "/@dt", fmt::format("value {}; accepted: finite, >= 0", c.dt));

  h5::handle box = h5::open_group(f, "/box");
  c.box = lees_edwards_box(h5::read_attr_double(box, "length"), h5::read_attr_double(box, "shear_rate"),
                           h5::read_attr_double(box, "strain"));

  particle_state& s = c.state;
  s.species_table = detail::read_species(f, "/state/species");
  const h5::shape ts = detail::check_shape(f, "/state/type", {-1}, true);
  const hsize_t n = ts.dims[0];
  if (n == 0 || n > opt.max_grains)
    h5::fail(f, "/state/type", fmt::format("N = {} grains; accepted: 1 .. {}", n, opt.max_grains));
  const auto ni = static_cast<Eigen::Index>(n);
  const auto types = detail::read_int32s(f, "/state/type", n);
  s.type.assign(types.begin(), types.end());
  for (std::size_t i = 0; i < s.type.size(); ++i)
    if (s.type[i] < 0 || static_cast<std::size_t>(s.type[i]) >= s.species_table.size())
      h5::fail(f, fmt::format("/state/type[{}]", i),
               fmt::format("value {}; accepted: 0 .. {}", s.type[i], s.species_table.size() - 1));
  s.refresh_per_grain();
  s.id = detail::read_int64s(f, "/state/id", n);
  s.x = detail::read_coords(f, "/state/position", ni);
  s.v = detail::read_coords(f, "/state/velocity", ni);
  s.w = detail::read_coords(f, "/state/angular_velocity", ni);
  s.f = detail::read_coords(f, "/state/force", ni);
  s.torque = detail::read_coords(f, "/state/torque", ni);
  s.image = detail::read_images(f, "/state/image", ni);
  require_finite(f, "/state/force", s.f);
  require_finite(f, "/state/torque", s.torque);

  auto& nl = c.neighbors;
  h5::handle g = h5::open_group(f, "/neighbor_list");
  nl.skin = h5::read_attr_double(g, "skin");
  nl.strain_at_build = h5::read_attr_double(g, "strain_at_build");
  nl.length_at_build = h5::read_attr_double(g, "length_at_build");
  nl.reach_at_build = h5::read_attr_double(g, "reach_at_build");
  nl.builds = h5::read_attr_uint(g, "builds");
  for (const auto& [name, v] : {std::pair{"skin", nl.skin}, std::pair{"strain_at_build", nl.strain_at_build},
                                std::pair{"length_at_build", nl.length_at_build},
                                std::pair{"reach_at_build", nl.reach_at_build}})
    if (!(std::isfinite(v) && (std::string(name) == "strain_at_build" || v >= 0.0)))
      h5::fail(f, std::string("/neighbor_list@") + name, fmt::format("value {}; accepted: finite{}", v,
                                                                     std::string(name) == "strain_at_build" ? "" : ", >= 0"));
  const h5::shape rs = detail::check_shape(f, "/neighbor_list/row_start", {-1}, true);
  const bool built = rs.dims[0] != 0;
  if (built && rs.dims[0] != n + 1)
    h5::fail(f, "/neighbor_list/row_start", fmt::format("length {}; accepted: 0 (never built) or N + 1 = {}", rs.dims[0], n + 1));
  nl.row_start = detail::read_int32s(f, "/neighbor_list/row_start", rs.dims[0]);
  const h5::shape ns = detail::check_shape(f, "/neighbor_list/neighbors", {-1}, true);
  if (ns.dims[0] > (hsize_t{1} << 31) - 1 || (!built && ns.dims[0] != 0))
    h5::fail(f, "/neighbor_list/neighbors", fmt::format("length {}; accepted: the pair count (0 when never built)", ns.dims[0]));
  nl.neighbors = detail::read_int32s(f, "/neighbor_list/neighbors", ns.dims[0]);
  if (built) {
    if (nl.row_start.front() != 0 || nl.row_start.back() != static_cast<std::int32_t>(nl.neighbors.size()))
      h5::fail(f, "/neighbor_list/row_start",
               fmt::format("runs from {} to {}; accepted: from 0 to the pair count {}", nl.row_start.front(),
                           nl.row_start.back(), nl.neighbors.size()));
    // All of row_start first: a middle entry beyond the pair count would index out of the list.
    for (std::size_t i = 0; i < n; ++i)
      if (nl.row_start[i + 1] < nl.row_start[i])
        h5::fail(f, fmt::format("/neighbor_list/row_start[{}]", i + 1),
                 fmt::format("value {} below the previous {}; accepted: non-decreasing", nl.row_start[i + 1], nl.row_start[i]));
    for (std::size_t i = 0; i < n; ++i) {
      for (auto k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
        const auto j = nl.neighbors[static_cast<std::size_t>(k)];
        if (j <= static_cast<std::int32_t>(i) || j >= static_cast<std::int32_t>(n))
          h5::fail(f, fmt::format("/neighbor_list/neighbors[{}]", k),
                   fmt::format("value {} in the row of grain {}; accepted: {} .. {}", j, i, i + 1, n - 1));
      }
    }
  }
  nl.positions_at_build = detail::read_coords(f, "/neighbor_list/positions_at_build", built ? ni : 0);
  require_finite(f, "/neighbor_list/positions_at_build", nl.positions_at_build);

  const h5::shape hs = detail::check_shape(f, "/contacts/history", {-1, 3}, false);
  if (hs.dims[0] != 0 && hs.dims[0] != nl.neighbors.size())
    h5::fail(f, "/contacts/history",
             fmt::format("{} rows for {} listed pairs; accepted: one row per pair, or none (frictionless)", hs.dims[0],
                         nl.neighbors.size()));
  c.contact_history = read_matrix(f, "/contacts/history", static_cast<long long>(hs.dims[0]), 3);
  require_finite(f, "/contacts/history", c.contact_history);

  h5::handle rng = h5::open_group(f, "/rng");
  c.seed = h5::read_attr_uint(rng, "seed");
  h5::handle counters = h5::open_group(f, "/rng/counters");
  for (const auto& name : h5::attr_names(counters)) c.rng_counters[name] = h5::read_attr_uint(counters, name);
  h5::handle blobs = h5::open_group(f, "/blobs");
  for (const auto& name : h5::member_names(blobs)) c.blobs[name] = read_matrix(f, "/blobs/" + name, -1, -1);
  h5::handle strings = h5::open_group(f, "/strings");
  for (const auto& name : h5::attr_names(strings)) c.strings[name] = h5::read_attr_string(strings, name);

  c.meta = detail::read_metadata(f);
  validate_packing(s, c.box, path, opt);
  return c;
}

}  // namespace edwards::io
