#include "edwards/observables/msd.hpp"

#include "edwards/observables/unwrap.hpp"

namespace edwards {

msd::msd(std::uint64_t sample_interval, std::size_t max_lags, int axis)
    : table_("msd", "", "mean-square displacement (length^2) along axis " + std::to_string(axis), axis,
             sample_interval, max_lags) {}

namespace {
lag_table::row_function squares(const particle_state& s) {
  return [&s](std::size_t, const Eigen::ArrayXd& d) { return species_mean(s, d.square()); };
}
}  // namespace

std::size_t msd::add_origin(const observation& obs) { return table_.add_origin(obs, squares(obs.state)); }

void msd::sample(const observation& obs) { table_.record(obs, squares(obs.state)); }

}  // namespace edwards
