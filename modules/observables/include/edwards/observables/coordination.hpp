#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "edwards/observables/archive.hpp"
#include "edwards/geometry/neighbor_list.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// Two grains in contact (i < j): they overlap, R_i + R_j - |r_ij| > 0 under the minimum image.
struct contact_pair {
  Eigen::Index i = 0;
  Eigen::Index j = 0;
};

// All contacts of a state: the contact criterion of pair_force_field. Found with a zero-skin
// neighbour list (cell list, O(N); it falls back to all pairs in small boxes), which lists
// exactly the overlapping pairs, so the result equals the brute-force search.
std::vector<contact_pair> contact_pairs(const particle_state& s, const lees_edwards_box& box);
// The same contacts, in the same order, taken from a list of candidate pairs that holds them all
// (a force field's Verlet list): the same test on each, no list built. At a sample this is what
// keeps the rattler analysis from costing several force steps (docs/performance.md).
std::vector<contact_pair> contact_pairs(const particle_state& s, const lees_edwards_box& box,
                                        const neighbor_list& candidates);
// Contacts per grain, for states read from files or built by hand.
std::vector<int> coordination_numbers(const particle_state& s, const lees_edwards_box& box);

// Rattlers: grains with fewer than min_contacts contacts, removed iteratively, because removing
// a rattler takes its contacts away from its neighbours, which can then fall below the threshold
// too. The default 4 = d + 1 is the least a frictionless sphere needs to be held in 3-D (forces
// along normals only); frictional grains are commonly given 2. true marks a rattler.
std::vector<bool> find_rattlers(std::size_t n, const std::vector<contact_pair>& pairs, int min_contacts = 4);

struct coordination_values {
  double z = 0.0;              // 2 contacts / N
  double z_no_rattlers = 0.0;  // 2 contacts among non-rattlers / non-rattlers (0 if none is left)
  std::size_t rattlers = 0;
};
coordination_values measure_coordination(std::size_t n, const std::vector<contact_pair>& pairs, int min_contacts = 4);

// Series "coordination" with columns z, z_no_rattlers, rattler_fraction. z comes from
// observation.contact_numbers when given; the rattler analysis needs the contact network itself,
// which it takes from the positions (contact_pairs), through observation.contact_list when given.
class coordination {
 public:
  explicit coordination(int min_contacts = 4);
  void sample(const observation& obs);
  void reset() { series_ = empty_series(); }
  [[nodiscard]] std::string name() const { return "coordination"; }
  [[nodiscard]] std::vector<series> result() const { return {series_}; }
  void save(archive& a, const std::string& key) const { a.put_series(key, series_); }
  void restore(const archive& a, const std::string& key) { series_ = a.get_series(key, "coordination"); }
  [[nodiscard]] int min_contacts() const { return min_contacts_; }

 private:
  static series empty_series();
  int min_contacts_;
  series series_ = empty_series();
};

static_assert(observable<coordination>);

}  // namespace edwards
