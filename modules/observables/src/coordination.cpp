#include "edwards/observables/coordination.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "edwards/geometry/neighbor_list.hpp"

namespace edwards {

std::vector<contact_pair> contact_pairs(const particle_state& s, const lees_edwards_box& box) {
  std::vector<contact_pair> out;
  if (s.n() < 2) return out;
  neighbor_list list(0.0);  // zero skin: listed <=> |r_ij| < R_i + R_j
  list.build(s.x, s.radius, box);
  const auto& start = list.row_start();
  const auto& nbr = list.neighbors();
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (auto k = start[static_cast<std::size_t>(i)]; k < start[static_cast<std::size_t>(i) + 1]; ++k)
      out.push_back({i, static_cast<Eigen::Index>(nbr[static_cast<std::size_t>(k)])});
  return out;
}

std::vector<contact_pair> contact_pairs(const particle_state& s, const lees_edwards_box& box,
                                        const neighbor_list& candidates) {
  std::vector<contact_pair> out;
  const auto& start = candidates.row_start();
  const auto& nbr = candidates.neighbors();
  if (static_cast<Eigen::Index>(start.size()) != s.n() + 1)
    throw std::invalid_argument("contact_pairs: the candidate list has " + std::to_string(start.size()) +
                                " row starts for " + std::to_string(s.n()) + " grains (accepted: N + 1)");
  out.reserve(candidates.pair_count());
  for (Eigen::Index i = 0; i < s.n(); ++i)
    for (auto k = start[static_cast<std::size_t>(i)]; k < start[static_cast<std::size_t>(i) + 1]; ++k) {
      const auto j = static_cast<Eigen::Index>(nbr[static_cast<std::size_t>(k)]);
      // The zero-skin list's own test (neighbor_list.cpp), so the same pairs in the same order.
      const double cut = s.radius[i] + s.radius[j];
      if (box.minimum_image(vec3(s.x.col(i) - s.x.col(j))).squaredNorm() < cut * cut) out.push_back({i, j});
    }
  return out;
}

std::vector<int> coordination_numbers(const particle_state& s, const lees_edwards_box& box) {
  std::vector<int> z(s.size(), 0);
  for (const auto& c : contact_pairs(s, box)) {
    ++z[static_cast<std::size_t>(c.i)];
    ++z[static_cast<std::size_t>(c.j)];
  }
  return z;
}

std::vector<bool> find_rattlers(std::size_t n, const std::vector<contact_pair>& pairs, int min_contacts) {
  if (min_contacts < 0)
    throw std::invalid_argument("find_rattlers: min_contacts = " + std::to_string(min_contacts) + " (accepted: >= 0)");
  // The contact network in compressed rows (one allocation, not one per grain: a sample of a
  // 10^4-grain run spent more time allocating than removing rattlers).
  std::vector<std::size_t> first(n + 1, 0), neighbours(2 * pairs.size());
  for (const auto& c : pairs) {
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    if (i >= n || j >= n) throw std::invalid_argument("find_rattlers: contact pair index out of range [0, n)");
    ++first[i + 1];
    ++first[j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (const auto& c : pairs) {
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    neighbours[fill[i]++] = j;
    neighbours[fill[j]++] = i;
  }
  std::vector<int> z(n);
  std::vector<bool> rattler(n, false);
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < n; ++i) {
    z[i] = static_cast<int>(first[i + 1] - first[i]);
    if (z[i] < min_contacts) {
      rattler[i] = true;
      pending.push_back(i);
    }
  }
  // Each removal lowers its neighbours' counts; any that drop below the threshold follow.
  while (!pending.empty()) {
    const std::size_t i = pending.back();
    pending.pop_back();
    for (std::size_t k = first[i]; k < first[i + 1]; ++k) {
      const std::size_t j = neighbours[k];
      if (rattler[j]) continue;
      if (--z[j] < min_contacts) {
        rattler[j] = true;
        pending.push_back(j);
      }
    }
  }
  return rattler;
}

coordination_values measure_coordination(std::size_t n, const std::vector<contact_pair>& pairs, int min_contacts) {
  coordination_values out;
  if (n == 0) return out;
  out.z = 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(n);
  const auto rattler = find_rattlers(n, pairs, min_contacts);
  out.rattlers = static_cast<std::size_t>(std::count(rattler.begin(), rattler.end(), true));
  std::size_t kept = 0;
  for (const auto& c : pairs)
    kept += !rattler[static_cast<std::size_t>(c.i)] && !rattler[static_cast<std::size_t>(c.j)];
  const std::size_t left = n - out.rattlers;
  out.z_no_rattlers = left ? 2.0 * static_cast<double>(kept) / static_cast<double>(left) : 0.0;
  return out;
}

coordination::coordination(int min_contacts) : min_contacts_(min_contacts) {
  if (min_contacts < 0)
    throw std::invalid_argument("coordination: min_contacts = " + std::to_string(min_contacts) + " (accepted: >= 0)");
}

series coordination::empty_series() {
  return {"coordination", "", "mean contacts per grain z = 2 C / N, with and without rattlers",
          {"z", "z_no_rattlers", "rattler_fraction"}, {}, {}, {}};
}

void coordination::sample(const observation& obs) {
  const auto& s = obs.state;
  const auto n = s.size();
  auto c = measure_coordination(
      n, obs.contact_list ? contact_pairs(s, obs.box, *obs.contact_list) : contact_pairs(s, obs.box), min_contacts_);
  if (obs.contact_numbers) {
    if (obs.contact_numbers->size() != n)
      throw std::invalid_argument("coordination: observation.contact_numbers has " +
                                  std::to_string(obs.contact_numbers->size()) + " entries for " +
                                  std::to_string(n) + " grains");
    const double total = std::accumulate(obs.contact_numbers->begin(), obs.contact_numbers->end(), 0.0);
    c.z = n ? total / static_cast<double>(n) : 0.0;
  }
  Eigen::RowVectorXd row(3);
  row << c.z, c.z_no_rattlers, n ? static_cast<double>(c.rattlers) / static_cast<double>(n) : 0.0;
  series_.append(static_cast<long long>(obs.step), obs.time, row);
}

}  // namespace edwards
