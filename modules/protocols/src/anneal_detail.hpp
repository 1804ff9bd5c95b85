#pragma once
// Internal to the anneal experiment's sources.
#include <string>
#include <vector>

#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/anneal.hpp"

namespace edwards::anneal_detail {

// Results as attributes under /results, the endpoint table /results/endpoints, the shear energy
// series "shear_energy"; frame_names lists the frames in order (attribute /results frames).
void write_results(io::trajectory_writer& out, const anneal_summary& sum, const std::vector<std::string>& frame_names);

}  // namespace edwards::anneal_detail
