#include "edwards/io/trajectory_writer.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "records.hpp"

namespace edwards::io {

namespace {

constexpr hsize_t time_chunk = 256;  // frames per chunk of step/time: small files, few chunks

const char* const vector_elements[] = {"position", "velocity", "angular_velocity", "image"};

void check_sizes(const particle_state& s) {
  const auto n = s.n();
  if (n == 0) throw std::invalid_argument("trajectory_writer: state has N = 0 grains; accepted: N >= 1");
  if (s.x.cols() != n || s.v.cols() != n || s.w.cols() != n || s.image.cols() != n ||
      static_cast<Eigen::Index>(s.id.size()) != n || s.radius.size() != n || s.mass.size() != n)
    throw std::invalid_argument(fmt::format(
        "trajectory_writer: per-grain arrays differ in length (N = {}: x {}, v {}, w {}, image {}, id {}, radius {}, "
        "mass {}); accepted: all N",
        n, s.x.cols(), s.v.cols(), s.w.cols(), s.image.cols(), s.id.size(), s.radius.size(), s.mass.size()));
}

Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major(const Eigen::MatrixXd& m) {
  return m;
}

void write_attrs(hid_t obj, const attribute_list& attrs) {
  for (const auto& a : attrs) std::visit([&](const auto& v) { h5::write_attr(obj, a.first, v); }, a.second);
}

}  // namespace

struct trajectory_writer::impl {
  std::string path;
  std::string base;  // /particles/<group>
  run_metadata meta;
  h5::handle file;
  int frames = 0;
  std::vector<int> types;

  void create_frame_layout(const particle_state& s) {
    const auto n = static_cast<hsize_t>(s.n());
    h5::handle box = h5::require_group(file, base + "/box");
    h5::write_attr(box, "dimension", 3);
    h5::write_attr(box, "boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
    h5::write_attr(box, "shear_direction", "y");
    h5::write_attr(box, "gradient_direction", "z");
    for (const char* name : vector_elements) {
      const std::string g = base + "/" + name;
      h5::create_extensible(file, g + "/step", H5T_NATIVE_INT64, {}, time_chunk);
      h5::create_extensible(file, g + "/time", H5T_NATIVE_DOUBLE, {}, time_chunk);
      const bool integer = std::string(name) == "image";
      // No unit attribute: the values are in reduced units, which /h5md/modules/units states
      // (an H5MD unit attribute must be an SI expression, and readers refuse others, e.g.
      // MDAnalysis: "length unit 'R_u' is not recognized").
      h5::create_extensible(file, g + "/value", integer ? H5T_NATIVE_INT32 : H5T_NATIVE_DOUBLE, {n, 3}, 1);
    }
    // The H5MD box: edges as a time-dependent element (the offset changes every frame), its
    // value the three edge vectors as rows: a = (L, 0, 0), b = (0, L, 0), c = (0, yz, L), the
    // lattice LAMMPS writes (docs/lammps.md). Standard readers (MDAnalysis, VMD's plugin) build
    // the triclinic cell from it.
    const std::string edges = base + "/box/edges";
    h5::create_extensible(file, edges + "/step", H5T_NATIVE_INT64, {}, time_chunk);
    h5::create_extensible(file, edges + "/time", H5T_NATIVE_DOUBLE, {}, time_chunk);
    h5::create_extensible(file, edges + "/value", H5T_NATIVE_DOUBLE, {3, 3}, time_chunk);
    // Per frame, as extra data no standard reader needs: box length and the Lees-Edwards state
    // (the strain is not recoverable from the tilt, which is taken modulo L), so a frame
    // restores its box exactly.
    const std::string le = base + "/box/lees_edwards";
    h5::create_extensible(file, le + "/step", H5T_NATIVE_INT64, {}, time_chunk);
    h5::create_extensible(file, le + "/time", H5T_NATIVE_DOUBLE, {}, time_chunk);
    h5::handle lev = h5::create_extensible(file, le + "/value", H5T_NATIVE_DOUBLE, {4}, time_chunk);
    h5::write_attr(lev, "columns", std::vector<std::string>{"length", "offset", "strain", "shear_rate"});

    std::vector<std::int32_t> type(s.type.begin(), s.type.end());
    h5::write_dataset(file, base + "/species", type.data(), {n});
    h5::write_dataset(file, base + "/id", s.id.data(), {n});
    h5::write_dataset(file, base + "/radius", s.radius.data(), {n});
    h5::write_dataset(file, base + "/mass", s.mass.data(), {n});
    detail::write_species(file, "/parameters/species", s.species_table);
    types = s.type;
  }
};

trajectory_writer::trajectory_writer(const std::string& path, const run_metadata& meta, std::string group)
    : impl_(std::make_unique<impl>()) {
  if (group.empty() || group.find('/') != std::string::npos)
    throw std::invalid_argument("trajectory_writer: particle group name '" + group +
                                "'; accepted: a non-empty name without '/'");
  impl_->path = path;
  impl_->base = "/particles/" + group;
  impl_->meta = meta;
  impl_->file = h5::create_file(path);
  detail::write_metadata(impl_->file, meta);
  h5::require_group(impl_->file, impl_->base);
  flush();
}

trajectory_writer::~trajectory_writer() = default;
trajectory_writer::trajectory_writer(trajectory_writer&&) noexcept = default;
trajectory_writer& trajectory_writer::operator=(trajectory_writer&&) noexcept = default;

const std::string& trajectory_writer::path() const { return impl_->path; }
int trajectory_writer::frames() const { return impl_->frames; }

void trajectory_writer::append(const particle_state& s, const lees_edwards_box& box, std::uint64_t step, double time) {
  check_sizes(s);
  auto& m = *impl_;
  if (!m.file.valid()) throw std::logic_error("trajectory_writer::append: file already closed");
  if (m.frames == 0) {
    m.create_frame_layout(s);
  } else if (s.type != m.types) {
    throw std::invalid_argument(fmt::format("trajectory_writer::append: grains changed (N = {}, first frame N = {}); "
                                            "accepted: the same grains and types in every frame",
                                            s.size(), m.types.size()));
  }
  const auto st = static_cast<std::int64_t>(step);
  auto add_time = [&](const std::string& g) {
    h5::handle ds(H5Dopen2(m.file, (g + "/step").c_str(), H5P_DEFAULT), H5Dclose);
    h5::append_row(ds, H5T_NATIVE_INT64, &st);
    h5::handle dt(H5Dopen2(m.file, (g + "/time").c_str(), H5P_DEFAULT), H5Dclose);
    h5::append_row(dt, H5T_NATIVE_DOUBLE, &time);
  };
  auto add_value = [&](const std::string& g, hid_t type, const void* data) {
    add_time(g);
    h5::handle dv(H5Dopen2(m.file, (g + "/value").c_str(), H5P_DEFAULT), H5Dclose);
    h5::append_row(dv, type, data);
  };
  add_value(m.base + "/position", H5T_NATIVE_DOUBLE, s.x.data());
  add_value(m.base + "/velocity", H5T_NATIVE_DOUBLE, s.v.data());
  add_value(m.base + "/angular_velocity", H5T_NATIVE_DOUBLE, s.w.data());
  add_value(m.base + "/image", H5T_NATIVE_INT, s.image.data());
  const double le[4] = {box.length(), box.offset(), box.strain(), box.shear_rate()};
  add_value(m.base + "/box/lees_edwards", H5T_NATIVE_DOUBLE, le);

  const double L = box.length();
  const double edges[9] = {L, 0.0, 0.0, 0.0, L, 0.0, 0.0, detail::yz_tilt(box), L};
  add_value(m.base + "/box/edges", H5T_NATIVE_DOUBLE, edges);

  // The box attributes describe the latest frame.
  h5::handle b = h5::open_group(m.file, m.base + "/box");
  h5::write_attr(b, "lees_edwards_offset", box.offset());
  h5::write_attr(b, "strain", box.strain());
  h5::write_attr(b, "shear_rate", box.shear_rate());
  ++m.frames;
  flush();
}

void trajectory_writer::write_series(const series& s) { write_series_at("/observables/", s); }

void trajectory_writer::write_result_series(const series& s) { write_series_at("/results/series/", s); }

void trajectory_writer::write_series_at(const std::string& group, const series& s) {
  auto& m = *impl_;
  const auto n = static_cast<std::size_t>(s.samples());
  const auto cols = static_cast<std::size_t>(s.values.cols());
  if (s.name.empty() || s.name.find('/') != std::string::npos)
    throw std::invalid_argument("write_series: name '" + s.name + "'; accepted: non-empty, without '/'");
  if (s.step.size() != n || (n > 0 && static_cast<std::size_t>(s.values.rows()) != n) ||
      (!s.columns.empty() && s.columns.size() != cols && n > 0))
    throw std::invalid_argument(fmt::format("write_series '{}': {} steps, {} times, values {} x {}, {} column names; "
                                            "accepted: equal sample counts and one name per column",
                                            s.name, s.step.size(), n, s.values.rows(), cols, s.columns.size()));
  const std::string g = group + s.name;
  h5::remove_if_exists(m.file, g);
  h5::handle grp = h5::require_group(m.file, g);
  std::vector<std::int64_t> steps(s.step.begin(), s.step.end());
  h5::write_dataset(m.file, g + "/step", steps.data(), {n});
  h5::write_dataset(m.file, g + "/time", s.time.data(), {n});
  const auto values = row_major(n > 0 ? s.values : Eigen::MatrixXd(0, static_cast<Eigen::Index>(s.columns.size())));
  h5::handle v = h5::write_dataset(m.file, g + "/value", values.data(),
                                   {n, static_cast<hsize_t>(values.cols())});
  // The quantity's dimension in reduced units ("energy", "length", ...), not an H5MD unit
  // attribute, which would have to be an SI expression (/h5md/modules/units says reduced).
  h5::write_attr(grp, "dimension", s.unit);
  h5::write_attr(grp, "description", s.description);
  h5::write_attr(grp, "columns", s.columns);
  flush();
}

void trajectory_writer::write_dataset(const std::string& path_in_file, const Eigen::MatrixXd& mat,
                                      const attribute_list& attrs) {
  const auto rm = row_major(mat);
  h5::handle d = h5::write_dataset(impl_->file, path_in_file, rm.data(),
                                   {static_cast<hsize_t>(mat.rows()), static_cast<hsize_t>(mat.cols())});
  write_attrs(d, attrs);
  flush();
}

void trajectory_writer::write_dataset(const std::string& path_in_file, const std::vector<double>& v,
                                      const attribute_list& attrs) {
  h5::handle d = h5::write_dataset(impl_->file, path_in_file, v.data(), {v.size()});
  write_attrs(d, attrs);
  flush();
}

void trajectory_writer::set_attribute(const std::string& object_path, const std::string& name,
                                      const parameter_value& value) {
  auto& f = impl_->file;
  h5::handle obj;
  if (h5::exists(f, object_path)) obj = h5::handle(H5Oopen(f, object_path.c_str(), H5P_DEFAULT), H5Oclose);
  else obj = h5::require_group(f, object_path);
  if (!obj.valid()) h5::fail(f, object_path, "cannot open object for an attribute");
  std::visit([&](const auto& v) { h5::write_attr(obj, name, v); }, value);
  flush();
}

void trajectory_writer::flush() {
  if (impl_->file.valid() && H5Fflush(impl_->file, H5F_SCOPE_GLOBAL) < 0)
    throw io_error(impl_->path, "file", "H5Fflush failed: " + h5::last_error());
}

void trajectory_writer::close() {
  if (!impl_->file.valid()) return;
  flush();
  if (!impl_->file.close()) throw io_error(impl_->path, "file", "closing failed: " + h5::last_error());
}

}  // namespace edwards::io
