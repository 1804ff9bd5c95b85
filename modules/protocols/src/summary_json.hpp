#pragma once
// The JSON document under a summary_writer, for the library's own writers that build nested
// structures directly (population's curves and points). Ordered: keys stay as written, the header
// first and the parameters in the file's order. Private: nlohmann_json is not part of the
// installed interface.
#include <nlohmann/json.hpp>

#include "edwards/protocols/summary.hpp"

namespace edwards {

struct summary_access {
  static nlohmann::ordered_json& json(summary_writer& w);
};

// NaN (an error that cannot be given) as null: JSON has no NaN.
nlohmann::ordered_json summary_number(double v);
nlohmann::ordered_json summary_value_error(double value, double error);

}  // namespace edwards
