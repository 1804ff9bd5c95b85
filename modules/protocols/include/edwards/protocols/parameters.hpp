#pragma once
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "edwards/contact/contact_parameters.hpp"
#include "edwards/io/run_metadata.hpp"

namespace edwards {

// The one shape of every range error: field, value, accepted range.
inline void require_range(const std::string& field, double value, bool ok, const std::string& accepted) {
  if (!ok) throw std::invalid_argument(fmt::format("{} = {} is out of range; accepted: {}", field, value, accepted));
}

// Records a contact law in a file's parameters.
inline void record_contact(io::run_metadata& meta, const contact_parameters& c) {
  meta.set("shear_modulus", c.shear_modulus).set("poisson_ratio", c.poisson_ratio).set("friction", c.friction);
  meta.set("damping", c.damping).set("eta_n", c.eta_n).set("tangential_ratio", c.tangential_ratio);
  meta.set("gamma_n", c.gamma_n).set("gamma_t", c.gamma_t).set("restitution", c.restitution);
  meta.set("k_n", c.k_n()).set("k_t", c.k_t());
}

}  // namespace edwards
