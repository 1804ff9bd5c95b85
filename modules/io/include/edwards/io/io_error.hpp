#pragma once
#include <stdexcept>
#include <string>

namespace edwards::io {

// Everything the readers refuse: the message names the file, the field (an HDF5 path, a LAMMPS
// section or header keyword), the value found and the accepted range. file() and field() are kept
// apart so callers and tests can check them without parsing the message.
class io_error : public std::runtime_error {
 public:
  io_error(std::string file, std::string field, const std::string& what)
      : std::runtime_error(file + ": " + field + ": " + what), file_(std::move(file)), field_(std::move(field)) {}
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

}  // namespace edwards::io
