#include "edwards/io/lammps_data.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "records.hpp"

namespace edwards::io {

// ---------------------------------------------------------------------------------------------
// Writing

void write_lammps_data(std::ostream& out, const particle_state& s, const lees_edwards_box& box,
                       const std::string& comment) {
  const auto n = s.n();
  if (n == 0 || s.x.cols() != n || s.v.cols() != n || s.w.cols() != n || s.image.cols() != n ||
      static_cast<Eigen::Index>(s.id.size()) != n || s.radius.size() != n || s.mass.size() != n)
    throw std::invalid_argument(fmt::format("write_lammps_data: N = {} with per-grain arrays of other lengths; "
                                            "accepted: N >= 1 and every array of length N", n));
  for (std::size_t i = 0; i < s.id.size(); ++i)
    if (s.id[i] <= 0)
      throw std::invalid_argument(fmt::format("write_lammps_data: id[{}] = {}; accepted: > 0 (LAMMPS atom ids)", i, s.id[i]));
  const double L = box.length();
  const double yz = detail::yz_tilt(box);  // LAMMPS accepts |yz| <= L/2
  std::string title = comment;
  std::replace(title.begin(), title.end(), '\n', ' ');
  std::string buf;
  auto o = std::back_inserter(buf);
  fmt::format_to(o, "{}\n\n{} atoms\n{} atom types\n\n", title.empty() ? "edwards packing" : title, n,
                 s.species_table.size());
  fmt::format_to(o, "0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n0 {:.17g} zlo zhi\n", L, L, L);
  fmt::format_to(o, "0 0 {:.17g} xy xz yz\n\nAtoms # sphere\n\n", yz);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double diameter = 2.0 * s.radius[i];
    const double density = s.mass[i] / (std::numbers::pi * diameter * diameter * diameter / 6.0);
    fmt::format_to(o, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {} {}\n", s.id[static_cast<std::size_t>(i)],
                   s.type[static_cast<std::size_t>(i)] + 1, diameter, density, s.x(0, i), s.x(1, i), s.x(2, i),
                   s.image(0, i), s.image(1, i), s.image(2, i));
  }
  fmt::format_to(o, "\nVelocities\n\n");
  for (Eigen::Index i = 0; i < n; ++i)
    fmt::format_to(o, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", s.id[static_cast<std::size_t>(i)],
                   s.v(0, i), s.v(1, i), s.v(2, i), s.w(0, i), s.w(1, i), s.w(2, i));
  out << buf;
}

void write_lammps_data(const std::string& path, const particle_state& s, const lees_edwards_box& box,
                       const std::string& comment) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw io_error(tmp, "file", "cannot open for writing");
    write_lammps_data(out, s, box, comment);
    out.close();
    if (!out) throw io_error(tmp, "file", "write failed");
  }
  detail::commit_file(tmp, path);
}

// ---------------------------------------------------------------------------------------------
// Reading

namespace {

struct text_line {
  std::size_t number = 0;  // 1-based
  std::vector<std::string_view> tokens;
  std::string_view comment;  // after '#', trimmed
};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

text_line split(std::string_view raw, std::size_t number) {
  text_line l;
  l.number = number;
  const auto hash = raw.find('#');
  std::string_view body = raw.substr(0, hash);
  if (hash != std::string_view::npos) l.comment = trim(raw.substr(hash + 1));
  std::size_t p = 0;
  while (p < body.size()) {
    while (p < body.size() && (body[p] == ' ' || body[p] == '\t' || body[p] == '\r')) ++p;
    std::size_t q = p;
    while (q < body.size() && body[q] != ' ' && body[q] != '\t' && body[q] != '\r') ++q;
    if (q > p) l.tokens.push_back(body.substr(p, q - p));
    p = q;
  }
  return l;
}

const std::set<std::string, std::less<>> refused_sections = {
    "Masses", "Bonds", "Angles", "Dihedrals", "Impropers", "Bond Coeffs", "Angle Coeffs", "Dihedral Coeffs",
    "Improper Coeffs", "BondBond Coeffs", "BondAngle Coeffs", "MiddleBondTorsion Coeffs", "EndBondTorsion Coeffs",
    "AngleTorsion Coeffs", "AngleAngleTorsion Coeffs", "BondBond13 Coeffs", "AngleAngle Coeffs", "Ellipsoids",
    "Lines", "Triangles", "Bodies", "Bond Type Labels", "Angle Type Labels", "Dihedral Type Labels",
    "Improper Type Labels"};

struct atom_line {
  std::int64_t id;
  int type;
  double diameter, density;
  vec3 x;
  Eigen::Vector3i image;
};

class lammps_parser {
 public:
  lammps_parser(std::string text, std::string source, double density_default, const validation_options& opt)
      : text_(std::move(text)), src_(std::move(source)), density_default_(density_default), opt_(opt) {
    std::size_t start = 0, number = 1;
    while (start <= text_.size()) {
      auto end = text_.find('\n', start);
      if (end == std::string::npos) end = text_.size();
      lines_.push_back(split(std::string_view(text_).substr(start, end - start), number++));
      if (number == 2) title_ = std::string(trim(std::string_view(text_).substr(start, end - start)));
      start = end + 1;
    }
  }

  loaded_packing parse() {
    if (text_.empty()) fail("file", "is empty; accepted: a LAMMPS data file");
    std::size_t k = 1;  // line 1 is the title
    for (; k < lines_.size(); ++k) {
      const auto& l = lines_[k];
      if (l.tokens.empty()) continue;
      if (!header(l)) break;
    }
    while (k < lines_.size()) {
      const auto& l = lines_[k];
      if (l.tokens.empty()) {
        ++k;
        continue;
      }
      k = section(k);
    }
    return finish();
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& what) const { throw io_error(src_, field, what); }

  double number(std::string_view tok, const std::string& field, std::size_t line) const {
    double v = 0.0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (r.ec != std::errc{} || r.ptr != tok.data() + tok.size())
      fail(field, fmt::format("line {}: '{}' is not a number", line, tok));
    return v;
  }
  std::int64_t integer(std::string_view tok, const std::string& field, std::size_t line) const {
    std::int64_t v = 0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (r.ec != std::errc{} || r.ptr != tok.data() + tok.size())
      fail(field, fmt::format("line {}: '{}' is not an integer", line, tok));
    return v;
  }

  static bool is_number_token(std::string_view tok) {
    double v = 0.0;
    const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    return r.ec == std::errc{} && r.ptr == tok.data() + tok.size();
  }

  std::string keyword(const text_line& l, std::size_t from) const {
    std::string k;
    for (std::size_t i = from; i < l.tokens.size(); ++i) {
      if (!k.empty()) k += ' ';
      k.append(l.tokens[i]);
    }
    return k;
  }

  // Returns false when the line is not a header line (the first section keyword).
  bool header(const text_line& l) {
    if (!is_number_token(l.tokens[0])) return false;
    const auto& t = l.tokens;
    if (t.size() == 4 && (keyword(l, 2) == "xlo xhi" || keyword(l, 2) == "ylo yhi" || keyword(l, 2) == "zlo zhi")) {
      const std::string kw = keyword(l, 2);
      const int axis = kw[0] - 'x';
      lo_[axis] = number(t[0], kw, l.number);
      hi_[axis] = number(t[1], kw, l.number);
      if (!(std::isfinite(lo_[axis]) && std::isfinite(hi_[axis]) && hi_[axis] > lo_[axis]))
        fail(kw, fmt::format("line {}: {} {}; accepted: finite bounds with lo < hi", l.number, lo_[axis], hi_[axis]));
      has_bound_[axis] = true;
      return true;
    }
    if (t.size() == 6 && keyword(l, 3) == "xy xz yz") {
      for (int k = 0; k < 3; ++k) tilt_[k] = number(t[static_cast<std::size_t>(k)], "xy xz yz", l.number);
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(tilt_[k])) fail("xy xz yz", fmt::format("line {}: tilt {} is not finite", l.number, tilt_[k]));
      return true;
    }
    const std::string kw = keyword(l, 1);
    if (kw == "atoms" || kw == "atom types") {
      const auto v = integer(t[0], kw, l.number);
      const auto limit = kw == "atoms" ? static_cast<std::int64_t>(opt_.max_grains) : std::int64_t{1'000'000};
      if (v < 1 || v > limit) fail(kw, fmt::format("line {}: {}; accepted: 1 .. {}", l.number, v, limit));
      (kw == "atoms" ? atoms_ : types_) = v;
      return true;
    }
    static const std::set<std::string, std::less<>> topology = {
        "bonds", "angles", "dihedrals", "impropers", "bond types", "angle types", "dihedral types", "improper types",
        "ellipsoids", "lines", "triangles", "bodies"};
    if (topology.contains(kw)) {
      const auto v = integer(t[0], kw, l.number);
      if (v != 0)
        fail(kw, fmt::format("line {}: {} {}; accepted: 0 (atom_style sphere has no {})", l.number, v, kw, kw));
      return true;
    }
    if (t.size() == 5 && t[1] == "extra" && t[3] == "per" && t[4] == "atom") return true;  // storage hints
    fail("header", fmt::format("line {}: unrecognised header line '{}'", l.number, keyword(l, 0)));
  }

  // Body lines of a section: blank lines skipped; a non-numeric line before `count` means missing lines.
  std::size_t body(std::size_t k, std::size_t count, const std::string& name, const auto& each) {
    std::size_t found = 0;
    for (; k < lines_.size() && found < count; ++k) {
      const auto& l = lines_[k];
      if (l.tokens.empty()) continue;
      if (!is_number_token(l.tokens[0])) break;
      each(l);
      ++found;
    }
    if (found < count)
      fail(name, fmt::format("{} lines found; the header declares {}{}", found, count,
                             k < lines_.size() ? fmt::format(" (line {} starts the next section)", lines_[k].number) : ""));
    return k;
  }

  std::size_t section(std::size_t k) {
    const auto& l = lines_[k];
    const std::string name = keyword(l, 0);
    if (refused_sections.contains(name))
      fail(name, fmt::format("line {}: section '{}' makes no sense for atom_style sphere ({}); accepted sections: Atoms, "
                             "Velocities, Pair Coeffs, PairIJ Coeffs, Atom Type Labels",
                             l.number, name,
                             name == "Masses" ? "each grain's mass comes from its diameter and density"
                                              : "spheres have no bonds, shapes or bodies"));
    if (!seen_.insert(name).second) fail(name, fmt::format("line {}: section appears twice", l.number));
    if (atoms_ == 0) fail("atoms", "the header declares no 'N atoms' line before the first section");
    if (types_ == 0) fail("atom types", "the header declares no 'N atom types' line before the first section");
    const auto n = static_cast<std::size_t>(atoms_);
    const auto nt = static_cast<std::size_t>(types_);
    if (name == "Atoms") {
      if (!l.comment.empty() && l.comment != "sphere")
        fail("Atoms", fmt::format("line {}: atom style '{}'; accepted: sphere", l.number, l.comment));
      return body(k + 1, n, "Atoms", [&](const text_line& a) { atom(a); });
    }
    if (name == "Velocities") {
      return body(k + 1, n, "Velocities", [&](const text_line& a) {
        if (a.tokens.size() != 7)
          fail("Velocities", fmt::format("line {}: {} columns; accepted: 7 (id vx vy vz wx wy wz)", a.number, a.tokens.size()));
        std::array<double, 6> v{};
        for (std::size_t c = 0; c < 6; ++c) v[c] = number(a.tokens[c + 1], "Velocities", a.number);
        velocities_.emplace_back(integer(a.tokens[0], "Velocities", a.number), v, a.number);
      });
    }
    if (name == "Pair Coeffs") return body(k + 1, nt, name, [](const text_line&) {});
    if (name == "PairIJ Coeffs") return body(k + 1, nt * (nt + 1) / 2, name, [](const text_line&) {});
    if (name == "Atom Type Labels")
      return body(k + 1, nt, name, [&](const text_line& a) {
        if (a.tokens.size() != 2) fail(name, fmt::format("line {}: accepted: 'type label'", a.number));
        const auto t = integer(a.tokens[0], name, a.number);
        if (t < 1 || t > types_) fail(name, fmt::format("line {}: type {}; accepted: 1 .. {}", a.number, t, types_));
        labels_[static_cast<int>(t)] = std::string(a.tokens[1]);
      });
    fail(name, fmt::format("line {}: unknown section or header line '{}'; accepted sections: Atoms, Velocities, Pair "
                           "Coeffs, PairIJ Coeffs, Atom Type Labels",
                           l.number, name));
  }

  void atom(const text_line& a) {
    const auto cols = a.tokens.size();
    if (cols != 6 && cols != 7 && cols != 9 && cols != 10)
      fail("Atoms", fmt::format("line {}: {} columns; accepted: 7 or 10 (id type diameter density x y z [ix iy iz]), "
                                "or 6 or 9 without density",
                                a.number, cols));
    const bool has_density = cols == 7 || cols == 10;
    atom_line r{};
    r.id = integer(a.tokens[0], "Atoms", a.number);
    const auto type = integer(a.tokens[1], "Atoms", a.number);
    if (r.id < 1) fail("Atoms", fmt::format("line {}: id {}; accepted: >= 1", a.number, r.id));
    if (type < 1 || type > types_) fail("Atoms", fmt::format("line {}: type {}; accepted: 1 .. {}", a.number, type, types_));
    r.type = static_cast<int>(type);
    r.diameter = number(a.tokens[2], "Atoms", a.number);
    r.density = has_density ? number(a.tokens[3], "Atoms", a.number) : density_default_;
    if (!(std::isfinite(r.diameter) && r.diameter > 0.0))
      fail("Atoms", fmt::format("line {}: diameter {}; accepted: finite, > 0", a.number, r.diameter));
    if (!(std::isfinite(r.density) && r.density > 0.0))
      fail("Atoms", fmt::format("line {}: density {}; accepted: finite, > 0", a.number, r.density));
    const std::size_t p = has_density ? 4 : 3;
    for (int c = 0; c < 3; ++c) r.x[c] = number(a.tokens[p + static_cast<std::size_t>(c)], "Atoms", a.number);
    r.image.setZero();
    if (cols >= 9)
      for (int c = 0; c < 3; ++c) {
        const auto im = integer(a.tokens[p + 3 + static_cast<std::size_t>(c)], "Atoms", a.number);
        if (im < -(1 << 30) || im > (1 << 30))
          fail("Atoms", fmt::format("line {}: image flag {}; accepted: |flag| <= 2^30", a.number, im));
        r.image[c] = static_cast<int>(im);
      }
    if (!index_of_id_.emplace(r.id, atoms_list_.size()).second)
      fail("Atoms", fmt::format("line {}: id {} appears twice; accepted: unique ids", a.number, r.id));
    atoms_list_.push_back(r);
    atom_lines_.push_back(a.number);
  }

  loaded_packing finish() {
    static const char* const bound_names[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    for (int k = 0; k < 3; ++k)
      if (!has_bound_[k]) fail(bound_names[k], "missing header line");
    if (!seen_.contains("Atoms")) fail("Atoms", "missing section");
    const double L = hi_[0] - lo_[0];
    for (int k = 1; k < 3; ++k)
      if (std::abs((hi_[k] - lo_[k]) - L) > 1e-12 * L)
        fail(bound_names[k], fmt::format("box edges {}, {}, {} are not cubic; accepted: three equal edges", L,
                                         hi_[1] - lo_[1], hi_[2] - lo_[2]));
    if (std::abs(tilt_[0]) > 1e-12 * L || std::abs(tilt_[1]) > 1e-12 * L)
      fail("xy xz yz", fmt::format("tilts xy = {}, xz = {}; accepted: 0 (only yz, the Lees-Edwards offset with flow "
                                   "along y and gradient along z, is supported)",
                                   tilt_[0], tilt_[1]));
    if (std::abs(tilt_[2]) > 0.5 * L * (1.0 + 1e-12))
      fail("xy xz yz", fmt::format("tilt yz = {}; accepted: |yz| <= L/2 = {} (LAMMPS's limit; a larger tilt is the "
                                   "same cell remapped by L)",
                                   tilt_[2], 0.5 * L));
    double offset = std::fmod(tilt_[2], L);
    if (offset < 0.0) offset += L;
    if (offset >= L) offset -= L;

    const auto n = static_cast<Eigen::Index>(atoms_list_.size());
    loaded_packing out;
    out.box = lees_edwards_box(L, 0.0, offset / L);
    particle_state& s = out.state;

    // Species by diameter, in order of the lowest type holding each diameter.
    std::vector<std::size_t> order(atoms_list_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return atoms_list_[a].type < atoms_list_[b].type; });
    std::map<double, int> species_of_diameter;
    std::vector<double> density_of;
    std::vector<int> first_type;
    s.type.assign(atoms_list_.size(), 0);
    for (std::size_t i : order) {
      const auto& a = atoms_list_[i];
      auto [it, added] = species_of_diameter.emplace(a.diameter, static_cast<int>(density_of.size()));
      if (added) {
        const double r = 0.5 * a.diameter;
        const double m = a.density * std::numbers::pi * a.diameter * a.diameter * a.diameter / 6.0;
        const auto label = labels_.find(a.type);
        s.species_table.push_back({label != labels_.end() ? label->second : fmt::format("type{}", a.type), r, m,
                                   0.4 * m * r * r});
        density_of.push_back(a.density);
        first_type.push_back(a.type);
      } else if (std::abs(a.density - density_of[static_cast<std::size_t>(it->second)]) >
                 1e-12 * density_of[static_cast<std::size_t>(it->second)]) {
        fail("Atoms", fmt::format("line {}: id {} (type {}) has density {} but type {} with the same diameter {} has "
                                  "density {}; accepted: one density per diameter (species are defined by diameter)",
                                  atom_lines_[i], a.id, a.type, a.density, first_type[static_cast<std::size_t>(it->second)],
                                  a.diameter, density_of[static_cast<std::size_t>(it->second)]));
      }
      s.type[i] = it->second;
    }
    s.refresh_per_grain();
    s.id.resize(atoms_list_.size());
    s.x.resize(3, n);
    s.image.resize(3, n);
    s.v = coords::Zero(3, n);
    s.w = coords::Zero(3, n);
    s.f = coords::Zero(3, n);
    s.torque = coords::Zero(3, n);
    const double tol = opt_.position_tolerance * L;
    const double yz = tilt_[2];
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& a = atoms_list_[static_cast<std::size_t>(i)];
      vec3 x(a.x[0] - lo_[0], a.x[1] - lo_[1], a.x[2] - lo_[2]);
      Eigen::Vector3i im = a.image;
      auto inside = [&](double c) { return c >= -tol && c < L + tol; };
      // LAMMPS keeps atoms in its sheared cell, y - yz z / L in [0, L); we keep the cube.
      const bool in_cube = inside(x[1]);
      const bool in_sheared = inside(x[1] - yz * x[2] / L);
      if (!inside(x[0]) || !inside(x[2]) || !(in_cube || in_sheared))
        fail("Atoms", fmt::format("line {}: id {} at ({}, {}, {}) is outside the box (edges {} from lo, tilt yz {}); "
                                  "accepted: inside the cell within {} L",
                                  atom_lines_[static_cast<std::size_t>(i)], a.id, a.x[0], a.x[1], a.x[2], L, yz,
                                  opt_.position_tolerance));
      if (!in_cube) {
        const double shift = std::floor(x[1] / L);
        x[1] -= shift * L;
        if (x[1] >= L) x[1] -= L;
        im[1] += static_cast<int>(shift);
      }
      s.x.col(i) = x;
      s.image.col(i) = im;
      s.id[static_cast<std::size_t>(i)] = a.id;
    }
    if (seen_.contains("Velocities")) {
      std::vector<char> done(atoms_list_.size(), 0);
      for (const auto& [id, v, line] : velocities_) {
        const auto it = index_of_id_.find(id);
        if (it == index_of_id_.end())
          fail("Velocities", fmt::format("line {}: id {} is not in the Atoms section", line, id));
        if (done[it->second]++)
          fail("Velocities", fmt::format("line {}: id {} appears twice; accepted: each atom once", line, id));
        const auto i = static_cast<Eigen::Index>(it->second);
        s.v.col(i) = vec3(v[0], v[1], v[2]);
        s.w.col(i) = vec3(v[3], v[4], v[5]);
      }
    }
    // Title: "... timestep = N ..." (as LAMMPS's write_data puts it).
    const auto ts = title_.find("timestep");
    if (ts != std::string::npos) {
      std::string rest = title_.substr(ts + 8);
      std::istringstream in(rest);
      char eq = 0;
      std::uint64_t step = 0;
      if ((in >> eq >> step) && eq == '=') out.step = step;
    }
    out.meta.code_version.clear();
    out.meta.program.clear();
    out.meta.set("lammps_title", title_);
    validate_packing(s, out.box, src_, opt_);
    return out;
  }

  std::string text_;
  std::string src_;
  double density_default_;
  validation_options opt_;
  std::vector<text_line> lines_;
  std::string title_;
  std::int64_t atoms_ = 0, types_ = 0;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0}, tilt_[3] = {0, 0, 0};
  bool has_bound_[3] = {false, false, false};
  std::set<std::string> seen_;
  std::vector<atom_line> atoms_list_;
  std::vector<std::size_t> atom_lines_;
  std::unordered_map<std::int64_t, std::size_t> index_of_id_;
  std::vector<std::tuple<std::int64_t, std::array<double, 6>, std::size_t>> velocities_;
  std::map<int, std::string> labels_;
};

}  // namespace

std::string why_not_lammps_data(std::istream& in) {
  // A data file declares its header within its first lines; 64 KiB is far more than any header
  // and little enough to read from any file before deciding.
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.empty()) return "the file is empty";
  for (std::size_t i = 0; i < head.size(); ++i) {
    const auto c = static_cast<unsigned char>(head[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f') || c == 0x7f)
      return fmt::format("byte {} is 0x{:02x}: binary, not text", i, c);
  }
  static const std::set<std::string, std::less<>> header_keywords = {"atoms",   "atom types", "xlo xhi",
                                                                     "ylo yhi", "zlo zhi",    "xy xz yz"};
  std::size_t start = head.find('\n');  // line 1 is a free title
  while (start != std::string::npos && start < head.size()) {
    const auto end = head.find('\n', start + 1);
    const text_line l = split(std::string_view(head).substr(start + 1, end - start - 1), 0);
    start = end;
    if (l.tokens.empty()) continue;
    if (l.tokens[0] == "Atoms") return {};
    double v = 0.0;
    const auto r = std::from_chars(l.tokens[0].data(), l.tokens[0].data() + l.tokens[0].size(), v);
    if (r.ec != std::errc{} || r.ptr != l.tokens[0].data() + l.tokens[0].size()) continue;
    std::string kw;  // the words after the numbers, as header() reads them
    for (const auto t : l.tokens)
      if (!t.empty() && (std::isalpha(static_cast<unsigned char>(t[0])) || !kw.empty())) {
        if (!kw.empty()) kw += ' ';
        kw.append(t);
      }
    if (header_keywords.contains(kw)) return {};
  }
  return "no LAMMPS header line ('N atoms', 'lo hi xlo xhi', ...) and no Atoms section";
}

loaded_packing parse_lammps_data(std::istream& in, const std::string& source, double density_default,
                                 const validation_options& opt) {
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return lammps_parser(std::move(text), source, density_default, opt).parse();
}

loaded_packing read_lammps_data(const std::string& path, double density_default, const validation_options& opt) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io_error(path, "file", "cannot open for reading");
  return parse_lammps_data(in, path, density_default, opt);
}

}  // namespace edwards::io
