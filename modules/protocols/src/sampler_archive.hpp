#pragma once
// An auxiliary-model sampler in a checkpoint's archive, exactly: what the anneal and population
// experiments save for every sampler they carry.
#include <string>

#include "edwards/ensembles/auxiliary_langevin.hpp"
#include "edwards/observables/archive.hpp"

namespace edwards {

// The per-grain arrays that change, the box, the parameters the schedules set, the clock, the
// noise seed and the step control's counters, under key + ".*".
void save_sampler(const auxiliary_langevin& d, archive& a, const std::string& key);
// A sampler that continues bit for bit; species, radii, masses and ids come from `grains`.
auxiliary_langevin restore_sampler(const archive& a, const std::string& key, const particle_state& grains,
                                   const auxiliary_field& field);

}  // namespace edwards
