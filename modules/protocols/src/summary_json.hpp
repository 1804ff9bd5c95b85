#pragma once
// The JSON document under a summary_writer, for the library's own writers that build nested
// structures directly (population's curves and points). Private: nlohmann_json is not part of
// the installed interface.
#include <nlohmann/json.hpp>

#include "edwards/protocols/summary.hpp"

namespace edwards {

struct summary_access {
  static nlohmann::json& json(summary_writer& w);
};

// NaN (an error that cannot be given) as null: JSON has no NaN.
nlohmann::json summary_number(double v);
nlohmann::json summary_value_error(double value, double error);

}  // namespace edwards
