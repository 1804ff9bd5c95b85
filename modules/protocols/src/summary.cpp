// summary.json: the shared header, values set by JSON pointer, the atomic write.
#include "edwards/protocols/summary.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

#include "edwards/core/units.hpp"
#include "edwards/protocols/run_output.hpp"
#include "summary_json.hpp"

namespace edwards {

using json = nlohmann::ordered_json;

json summary_number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json summary_value_error(double value, double error) {
  return {{"value", summary_number(value)}, {"error", summary_number(error)}};
}

std::string summary_path(const std::string& output) {
  const std::string ext = ".h5";
  std::string base = output;
  if (base.size() > ext.size() && base.compare(base.size() - ext.size(), ext.size(), ext) == 0)
    base.resize(base.size() - ext.size());
  return base + ".summary.json";
}

struct summary_writer::impl {
  json doc;
  unit_system reduced, paper;
  json& at(const std::string& pointer) {
    try {
      return doc[json::json_pointer(pointer)];
    } catch (const json::exception& e) {
      throw std::invalid_argument(fmt::format("summary: pointer '{}' is not accepted ({}); accepted: a JSON pointer "
                                              "such as /t_dyn/large/value",
                                              pointer, e.what()));
    }
  }
};

json& summary_access::json(summary_writer& w) { return w.impl_->doc; }

summary_writer::summary_writer(const io::run_metadata& meta) : impl_(std::make_unique<impl>()) {
  auto& m = *impl_;
  m.reduced = meta.units;
  // The paper's length, R1 + R2, in the file's length unit: recorded by runs that know their grains
  // (population), else the default grains' 1.714 (unit_system::paper()).
  double paper_length = unit_system::paper().length_m / meta.units.length_m;
  if (const auto* v = meta.find("length_unit_paper"); v && std::holds_alternative<double>(*v)) paper_length = std::get<double>(*v);
  m.paper = meta.units;
  m.paper.length_m = meta.units.length_m * paper_length;
  auto& j = m.doc;
  j["schema"] = "edwards.summary/1";
  j["subcommand"] = meta.subcommand;
  j["code_version"] = meta.code_version;
  j["seed"] = meta.seed;
  j["command_line"] = meta.command_line;
  j["creation_time"] = meta.creation_time.empty() ? io::run_metadata::now_utc() : meta.creation_time;
  j["units"] = {{"system", "reduced: G = 1, rho = 1, length R_u = " + meta.length_unit_name + " (the large radius R1)"},
                {"length_unit_m", meta.units.length_m},
                {"shear_modulus_pa", meta.units.shear_modulus_pa},
                {"density_kg_m3", meta.units.density_kg_m3},
                {"time_unit_s", meta.units.time_s()},
                {"paper_length_in_R_u", paper_length},
                {"paper_length_unit_m", m.paper.length_m},
                {"paper_conversion",
                 "*_paper_units: the paper's units, length R1 + R2 (the mean diameter, docs/units.md), same G and rho: "
                 "a quantity with length power p is divided by L^p (temperature, energy p = 3; force 2; time, length 1; "
                 "rate -1; pressure 0), L = paper_length_in_R_u; E_block and T_aux (force^2) p = 4"}};
  json params = json::object();
  for (const auto& [name, value] : meta.parameters) std::visit([&](const auto& v) { params[name] = v; }, value);
  j["parameters"] = params;
}

summary_writer::~summary_writer() = default;
summary_writer::summary_writer(summary_writer&&) noexcept = default;
summary_writer& summary_writer::operator=(summary_writer&&) noexcept = default;

summary_writer& summary_writer::number(const std::string& pointer, double v) {
  impl_->at(pointer) = summary_number(v);
  return *this;
}
summary_writer& summary_writer::integer(const std::string& pointer, std::int64_t v) {
  impl_->at(pointer) = v;
  return *this;
}
summary_writer& summary_writer::flag(const std::string& pointer, bool v) {
  impl_->at(pointer) = v;
  return *this;
}
summary_writer& summary_writer::text(const std::string& pointer, const std::string& v) {
  impl_->at(pointer) = v;
  return *this;
}
summary_writer& summary_writer::value_error(const std::string& pointer, double value, double error) {
  impl_->at(pointer) = summary_value_error(value, error);
  return *this;
}

double summary_writer::to_paper(double value, const std::string& dimension) const {
  return unit_system::convert(value, dimension, impl_->reduced, impl_->paper);
}

summary_writer& summary_writer::quantity(const std::string& pointer, double value, double error,
                                         const std::string& dimension) {
  value_error(pointer, value, error);
  // An error converts as its value (the factor is positive).
  return value_error(pointer + "_paper_units", to_paper(value, dimension), to_paper(error, dimension));
}

summary_writer& summary_writer::quantity_in(const std::string& map, const std::string& name, double value,
                                            double error, const std::string& dimension) {
  value_error(map + "/" + name, value, error);
  return value_error(map + "_paper_units/" + name, to_paper(value, dimension), to_paper(error, dimension));
}

summary_writer& summary_writer::embed(const std::string& pointer, const std::string& json_file) {
  json e = {{"file", json_file}, {"summary", nullptr}, {"note", ""}};
  std::ifstream in(json_file);
  if (!in) {
    e["note"] = "missing";
  } else {
    try {
      e["summary"] = json::parse(in);
    } catch (const json::exception& x) {
      e["note"] = std::string("unreadable: ") + x.what();
    }
  }
  impl_->at(pointer) = std::move(e);
  return *this;
}

std::string summary_writer::dump() const { return impl_->doc.dump(2) + "\n"; }

void summary_writer::write(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << dump();
    f.flush();
    if (!f) throw std::runtime_error(fmt::format("summary: cannot write {}", tmp));
  }
  publish_rename(tmp, path);
}

}  // namespace edwards
