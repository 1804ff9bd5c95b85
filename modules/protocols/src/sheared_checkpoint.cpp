#include "edwards/protocols/sheared_checkpoint.hpp"

#include <cmath>
#include <filesystem>
#include <variant>

#include <fmt/format.h>

namespace edwards {

void save_kinematics(const particle_state& s, archive& a, const std::string& key) {
  a.put(key + ".x", Eigen::MatrixXd(s.x));
  a.put(key + ".v", Eigen::MatrixXd(s.v));
  a.put(key + ".w", Eigen::MatrixXd(s.w));
  a.put(key + ".f", Eigen::MatrixXd(s.f));
  a.put(key + ".torque", Eigen::MatrixXd(s.torque));
  a.put(key + ".image", Eigen::MatrixXd(s.image.cast<double>()));
}

void restore_kinematics(particle_state& s, const archive& a, const std::string& key) {
  const auto n = s.n();
  s.x = a.matrix(key + ".x", 3, n);
  s.v = a.matrix(key + ".v", 3, n);
  s.w = a.matrix(key + ".w", 3, n);
  s.f = a.matrix(key + ".f", 3, n);
  s.torque = a.matrix(key + ".torque", 3, n);
  s.image = a.matrix(key + ".image", 3, n).cast<int>();
}

Eigen::MatrixXd totals_matrix(const force_totals& t) {
  Eigen::MatrixXd m(1, 11);
  m(0, 0) = t.energy;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m(0, 1 + 3 * a + b) = t.virial(a, b);
  m(0, 10) = static_cast<double>(t.contacts);
  return m;
}

force_totals totals_from(const Eigen::MatrixXd& m, const std::string& key) {
  if (m.rows() != 1 || m.cols() != 11 || !(m(0, 10) >= 0.0))
    throw std::invalid_argument(fmt::format("{}: {} x {}; accepted: 1 x 11 (energy, virial, contacts >= 0)", key,
                                            m.rows(), m.cols()));
  force_totals t;
  t.energy = m(0, 0);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t.virial(a, b) = m(0, 1 + 3 * a + b);
  t.contacts = static_cast<std::size_t>(m(0, 10));
  return t;
}

// ".state" = [on, axis, start] for one axis, [on, axis, start, axis_1, ...] for more; the first
// axis' signs under ".signs" and axis k's under ".signs_<k>" (a one-axis checkpoint unchanged).
void save_perturbation(const perturbation_force& f, archive& a, const std::string& key) {
  const bool on = !f.signs().empty();
  std::vector<std::int64_t> state{on ? 1 : 0, f.axis(), static_cast<std::int64_t>(f.start_step())};
  for (std::size_t k = 1; k < f.axes().size(); ++k) state.push_back(f.axes()[k].axis);
  a.put_integers(key + ".state", state);
  a.put(key + ".amplitude", Eigen::MatrixXd::Constant(1, 1, f.amplitude()));
  const auto signs = [](const std::vector<double>& e) {
    return Eigen::Map<const Eigen::VectorXd>(e.data(), static_cast<Eigen::Index>(e.size()));
  };
  a.put(key + ".signs", signs(f.signs()));
  for (std::size_t k = 1; k < f.axes().size(); ++k) a.put(fmt::format("{}.signs_{}", key, k), signs(f.axes()[k].eps));
}

void restore_perturbation(perturbation_force& f, const archive& a, const std::string& key) {
  const auto st = a.get_integers(key + ".state");
  if (st.size() < 3 || st.size() > 5 || st[2] < 0)
    throw std::invalid_argument("archive: '" + key + ".state' is not [on, axis, start, further axes]");
  f.clear();
  if (st[0] == 0) return;
  std::vector<perturbed_axis> axes;
  for (std::size_t k = 0; k + 2 < st.size(); ++k) {
    const auto& eps = a.matrix(k == 0 ? key + ".signs" : fmt::format("{}.signs_{}", key, k), -1, 1);
    axes.push_back({static_cast<int>(k == 0 ? st[1] : st[k + 2]), {eps.data(), eps.data() + eps.size()}});
  }
  f.set(a.matrix(key + ".amplitude", 1, 1)(0, 0), std::move(axes), static_cast<std::uint64_t>(st[2]));
}

archive archive_of(const io::checkpoint& c) { return {c.blobs, c.strings}; }

void put_archive(io::checkpoint& c, const archive& a) {
  for (const auto& [k, m] : a.matrices) c.blobs[k] = m;
  for (const auto& [k, s] : a.strings) c.strings[k] = s;
}

namespace {

std::string exact_text(const io::parameter_value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::string>) return x;
        else return fmt::format("{}", x);  // shortest round-trip form for doubles
      },
      v);
}

}  // namespace

void store_parameters(io::checkpoint& c, const std::string& protocol, const restart_parameters& p) {
  c.strings["protocol"] = protocol;
  for (const auto& q : p) c.strings["param." + q.name] = exact_text(q.value);
}

void check_parameters(const io::checkpoint& c, const std::string& file, const std::string& protocol,
                      const restart_parameters& p) {
  const auto it = c.strings.find("protocol");
  const std::string found = it == c.strings.end() ? std::string("none") : it->second;
  if (found != protocol)
    throw std::invalid_argument(fmt::format("--restart {}: protocol = '{}'; accepted: a checkpoint of `edwards {}`",
                                            file, found, protocol));
  for (const auto& q : p) {
    const auto saved = c.strings.find("param." + q.name);
    const auto now = exact_text(q.value);
    if (saved == c.strings.end())
      throw std::invalid_argument(fmt::format("--restart {}: parameter {} ({}) is not recorded in the checkpoint", file,
                                              q.name, q.option));
    if (saved->second != now)
      throw std::invalid_argument(fmt::format(
          "--restart {}: parameter {} ({}) = {} differs from the checkpoint's {}; accepted: the original run's "
          "value (a restart continues that run exactly)",
          file, q.name, q.option, now, saved->second));
  }
}

void add_contact_parameters(restart_parameters& p, const contact_parameters& c) {
  p.push_back({"shear_modulus", "the unit of stress, not an option", c.shear_modulus});
  p.push_back({"poisson_ratio", "--poisson-ratio", c.poisson_ratio});
  p.push_back({"friction", "--friction", c.friction});
  p.push_back({"damping", "--damping", c.damping});
  p.push_back({"eta_n", "--eta-n", c.eta_n});
  p.push_back({"tangential_ratio", "--tangential-ratio", c.tangential_ratio});
  p.push_back({"gamma_n", "--gamma-n", c.gamma_n});
  p.push_back({"gamma_t", "--gamma-t", c.gamma_t});
  p.push_back({"restitution", "--restitution", c.restitution});
}

std::string default_checkpoint_path(const std::string& output) {
  const std::string ext = ".h5";
  if (output.size() > ext.size() && output.compare(output.size() - ext.size(), ext.size(), ext) == 0)
    return output.substr(0, output.size() - ext.size()) + ".ckpt.h5";
  return output + ".ckpt.h5";
}

restart_output restart_output_of(const io::checkpoint& c, const archive& a, const std::string& file,
                                 const std::string& output, const std::string& command_line) {
  restart_output r;
  r.meta = c.meta;
  const auto restarts = r.meta.find("restarts");
  const bool counted = restarts && std::holds_alternative<std::int64_t>(*restarts);
  r.meta.set("restarts", static_cast<std::int64_t>(counted ? std::get<std::int64_t>(*restarts) + 1 : 1));
  r.meta.set("restart_command_line", command_line);
  const auto frames = a.get_integers("output.frames");
  if (frames.size() != 1 || frames[0] < 1)
    throw std::invalid_argument("--restart " + file + ": output.frames is not one count >= 1");
  r.frames = static_cast<int>(frames[0]);
  const auto& recorded = a.string("output.path");
  r.source = std::filesystem::exists(output) || !std::filesystem::exists(recorded) ? output : recorded;
  return r;
}

}  // namespace edwards
