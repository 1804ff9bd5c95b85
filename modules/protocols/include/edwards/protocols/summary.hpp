#pragma once
// summary.json: a run's headline numbers beside its HDF5 file, for scripts (schema:
// docs/reference/summary.md). Every summary starts with the same header (schema, subcommand,
// code version, seed, command line, units, parameters); the rest is set by JSON pointer
// ("/t_dyn/large/value"), so that this header needs no JSON library: nlohmann_json stays
// private to the library, and an installed user does not have to find it.
#include <cstdint>
#include <memory>
#include <string>

#include "edwards/io/run_metadata.hpp"

namespace edwards {

// <output> with ".h5" replaced by ".summary.json" (or ".summary.json" appended).
std::string summary_path(const std::string& output);

struct summary_access;  // the library's own code reaches the JSON document through it

class summary_writer {
 public:
  // The header from the metadata: schema "edwards.summary/1", subcommand, code_version, seed,
  // command_line, creation_time, units (the reduced system and the paper's: length R1 + R2, from
  // the parameter length_unit_paper when recorded, else unit_system::paper()), parameters.
  explicit summary_writer(const io::run_metadata& meta);
  ~summary_writer();
  summary_writer(summary_writer&&) noexcept;
  summary_writer& operator=(summary_writer&&) noexcept;

  // A value at a JSON pointer: missing objects are made on the way; an array index one past the
  // end appends ("/rows/0/..." starts an array). Non-finite numbers are written as null (JSON has
  // no NaN): an error that cannot be given is null.
  summary_writer& number(const std::string& pointer, double v);
  summary_writer& integer(const std::string& pointer, std::int64_t v);
  summary_writer& flag(const std::string& pointer, bool v);
  summary_writer& text(const std::string& pointer, const std::string& v);
  // {value, error}.
  summary_writer& value_error(const std::string& pointer, double value, double error);
  // {value, error} in reduced units at pointer, and the same in the paper's units at
  // pointer + "_paper_units"; dimension as unit_system::convert takes it ("temperature",
  // "energy", "force", "rate", "time", "length", "pressure", ...).
  summary_writer& quantity(const std::string& pointer, double value, double error, const std::string& dimension);
  // A quantity per species (or any name) in a map: {value, error} at map/name and at
  // map + "_paper_units"/name ("/t_kin_x", "large": /t_kin_x/large, /t_kin_x_paper_units/large).
  summary_writer& quantity_in(const std::string& map, const std::string& name, double value, double error,
                              const std::string& dimension);
  // A reduced value of `dimension` in the paper's units (as quantity() converts).
  [[nodiscard]] double to_paper(double value, const std::string& dimension) const;
  // The JSON held in another file (a stage's summary), or null with a note when it is missing
  // or unreadable: pointer = {"file": path, "summary": <its content> | null, "note": why}.
  summary_writer& embed(const std::string& pointer, const std::string& json_file);

  [[nodiscard]] std::string dump() const;
  // Atomically: to <path>.tmp, fsync, rename over <path> (a reader never sees half a file, and
  // a kill leaves the previous summary or none).
  void write(const std::string& path) const;

 private:
  friend struct summary_access;
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace edwards
