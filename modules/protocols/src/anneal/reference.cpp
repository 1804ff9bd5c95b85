// The shear reference of the anneal experiment (<E> during shear, T_dyn) and the T_Edw fit.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/core.h>

#include "edwards/io/trajectory_writer.hpp"
#include "edwards/protocols/anneal.hpp"

namespace edwards {

namespace {

// Integrated autocorrelation time in samples, Sokal's window: the sum runs to the first lag
// M >= 5 tau(M). 1 for uncorrelated samples.
double integrated_autocorrelation(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 4) return 1.0;
  const double m = mean(x);
  double c0 = 0.0;
  for (double v : x) c0 += (v - m) * (v - m);
  if (!(c0 > 0.0)) return 1.0;
  double tau = 1.0;
  for (std::size_t k = 1; k < n / 2; ++k) {
    double c = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) c += (x[i] - m) * (x[i + k] - m);
    tau += 2.0 * c / c0;
    if (static_cast<double>(k) >= 5.0 * tau) break;
  }
  return std::max(tau, 1.0);
}

}  // namespace

double shear_reference::z_score(double e) const {
  return energy_sd > 0.0 ? (e - energy_mean.value) / energy_sd : 0.0;
}

double shear_reference::percentile(double e) const {
  if (energy.empty()) return 0.0;
  const auto below = std::count_if(energy.begin(), energy.end(), [e](double v) { return v < e; });
  return 100.0 * static_cast<double>(below) / static_cast<double>(energy.size());
}

shear_reference make_shear_reference(std::vector<double> energy,
                                     std::vector<std::pair<std::string, estimate>> t_dyn_species,
                                     std::size_t batches) {
  if (batches < 2)
    throw std::invalid_argument(fmt::format("reference_batches = {} is out of range; accepted: >= 2", batches));
  if (energy.size() < 2 * batches)
    throw std::invalid_argument(fmt::format("shear reference: {} energy samples for {} batches; accepted: >= {}",
                                            energy.size(), batches, 2 * batches));
  shear_reference r;
  r.energy = std::move(energy);
  r.batches = batches;
  const double m = mean(r.energy);
  r.energy_sd = std::sqrt(variance(r.energy));
  // Batch means: the error of <E> from the scatter of `batches` consecutive block averages,
  // which is right when a block is much longer than the autocorrelation time (checked by tau).
  const std::size_t size = r.energy.size() / batches;
  std::vector<double> block(batches);
  for (std::size_t b = 0; b < batches; ++b)
    block[b] = std::accumulate(r.energy.begin() + static_cast<std::ptrdiff_t>(b * size),
                               r.energy.begin() + static_cast<std::ptrdiff_t>((b + 1) * size), 0.0) /
               static_cast<double>(size);
  r.energy_mean = {m, standard_error(block)};
  r.autocorrelation_samples = integrated_autocorrelation(r.energy);

  r.t_dyn_species = std::move(t_dyn_species);
  // A species whose estimate has no positive error cannot be weighted; a combined value <= 0 (a
  // noisy fdt run) is no temperature: both leave T_dyn absent, so the endpoints must be given.
  double wsum = 0.0, tsum = 0.0, esum = 0.0;
  for (const auto& [name, t] : r.t_dyn_species) {
    if (!(t.error > 0.0) || !std::isfinite(t.value)) continue;
    const double w = 1.0 / (t.error * t.error);
    wsum += w;
    tsum += w * t.value;
    esum += w * t.error;
  }
  if (wsum > 0.0 && tsum > 0.0) r.t_dyn = {tsum / wsum, esum / wsum};
  return r;
}

shear_reference read_shear_reference(const std::string& path, std::size_t batches, double skip, int force_index) {
  if (!(skip >= 0.0 && skip < 1.0))
    throw std::invalid_argument(fmt::format("reference_skip = {} is out of range; accepted: [0, 1)", skip));
  const series en = io::read_series(path, "energy");
  Eigen::Index col = -1;
  for (std::size_t k = 0; k < en.columns.size(); ++k)
    if (en.columns[k] == "E") col = static_cast<Eigen::Index>(k);
  if (col < 0) throw std::invalid_argument("shear reference " + path + ": series 'energy' has no column 'E'");
  const auto first = static_cast<Eigen::Index>(std::floor(skip * static_cast<double>(en.samples())));
  std::vector<double> e;
  for (Eigen::Index i = first; i < en.samples(); ++i) e.push_back(en.values(i, col));

  std::vector<std::pair<std::string, estimate>> species;
  const auto packing = io::read_packing(path);
  for (const auto& s : packing.state.species_table) {
    const std::string group = fmt::format("/results/f{}/{}", force_index, s.name);
    try {
      species.emplace_back(s.name, estimate{io::read_number(path, group, "T_dyn"),
                                            io::read_number(path, group, "T_dyn_error")});
    } catch (const io::io_error&) {
      // a `shear` file has no T_dyn: the endpoints must then be given
    }
  }
  auto r = make_shear_reference(std::move(e), std::move(species), batches);
  r.source = path;
  return r;
}

edwards_temperature find_edwards_temperature(const std::vector<double>& t_star, const std::vector<double>& energy,
                                             const std::vector<std::string>& names, estimate energy_mean,
                                             estimate t_dyn) {
  if (t_star.size() != energy.size() || names.size() != energy.size())
    throw std::invalid_argument("find_edwards_temperature: t_star, energy and names differ in length");
  edwards_temperature r;
  // Points sorted by log10 T*, distinct endpoints only.
  std::vector<std::size_t> order(t_star.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t_star[a] < t_star[b]; });
  std::vector<double> x, y;
  std::vector<std::string> label;
  for (std::size_t k : order) {
    if (!(t_star[k] > 0.0)) continue;
    if (!x.empty() && std::abs(std::log10(t_star[k]) - x.back()) < 1e-12) continue;
    x.push_back(std::log10(t_star[k]));
    y.push_back(energy[k]);
    label.push_back(names[k]);
  }
  if (x.size() < 2) {
    r.note = "fewer than two distinct T* endpoints";
    return r;
  }
  const double target = energy_mean.value;
  // Local fit: the first sign change of E - <E> (in increasing T*) and up to one neighbour on
  // each side; without a sign change, the three points at the end nearest to the crossing.
  std::size_t lo = 0, hi = 0;
  bool bracket = false;
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if ((y[k] - target) * (y[k + 1] - target) <= 0.0) {
      lo = k > 0 ? k - 1 : k;
      hi = std::min(x.size() - 1, k + 2);
      bracket = true;
      break;
    }
  if (!bracket) {
    // Increasing E(T*) assumed: all above <E> -> the low-T* end, all below -> the high end.
    const bool above = y.front() > target;
    const std::size_t m = std::min<std::size_t>(3, x.size());
    lo = above ? 0 : x.size() - m;
    hi = lo + m - 1;
  }
  const std::vector<double> fx(x.begin() + static_cast<std::ptrdiff_t>(lo), x.begin() + static_cast<std::ptrdiff_t>(hi + 1));
  const std::vector<double> fy(y.begin() + static_cast<std::ptrdiff_t>(lo), y.begin() + static_cast<std::ptrdiff_t>(hi + 1));
  r.used.assign(label.begin() + static_cast<std::ptrdiff_t>(lo), label.begin() + static_cast<std::ptrdiff_t>(hi + 1));
  r.fit = fit_line(fx, fy);
  const double b = r.fit.slope;
  // A slope that changes E by less than 1e-9 of <E> over the fitted range is no dependence at all
  // (identical endpoints, e.g. branches that never left the state they shared).
  if (!(b > 0.0) || b * (fx.back() - fx.front()) < 1e-9 * std::abs(target)) {
    r.note = fmt::format("E does not increase with T* in the fit (slope {:.3g} per decade)", b);
    return r;
  }
  const double x0 = (target - r.fit.intercept) / b;
  // Error of x0 = (<E> - a) / b: from <E> (independent of the fit) and from the fit's own
  // scatter (delta method with the covariance of intercept and slope; needs >= 3 points).
  // Far beyond the fitted endpoints a straight line says nothing: no value.
  const double beyond = x0 < fx.front() ? fx.front() - x0 : (x0 > fx.back() ? x0 - fx.back() : 0.0);
  if (!bracket && beyond > std::max(1.0, fx.back() - fx.front())) {
    r.note = fmt::format("not determined: the line reaches <E> {:.3g} decades beyond the endpoints", beyond);
    return r;
  }
  r.error_from_mean = energy_mean.error / b;
  const double var_fit = fx.size() > 2 ? (r.fit.intercept_error * r.fit.intercept_error +
                                          x0 * x0 * r.fit.slope_error * r.fit.slope_error + 2.0 * x0 * r.fit.covariance) /
                                             (b * b)
                                       : 0.0;
  r.error_from_fit = std::sqrt(std::max(var_fit, 0.0));
  const double sx = std::hypot(r.error_from_mean, r.error_from_fit);
  const double t = std::pow(10.0, x0);
  r.t_edw = {t, t * std::log(10.0) * sx};
  if (t_dyn.value > 0.0) r.ratio = ratio(r.t_edw, t_dyn);
  r.found = bracket;
  r.note = bracket ? (fx.size() > 2 ? "interpolated" : "interpolated between two points (no fit error)")
                   : "extrapolated: <E> is outside the final E of every endpoint";
  // With >= 3 points the slope has an error: a slope within 2 sigma of 0 makes x0 meaningless.
  if (fx.size() > 2 && b < 2.0 * r.fit.slope_error) {
    r.found = false;
    r.note += fmt::format("; slope {:.3g} +- {:.2g} per decade is not significant", b, r.fit.slope_error);
  }
  return r;
}

estimate endpoint_t_dyn(double option, const shear_reference& reference, const std::string& protocol) {
  const estimate t = option > 0.0 ? estimate{option, 0.0} : reference.t_dyn;
  if (!(t.value > 0.0))
    throw std::invalid_argument(protocol + ": t_dyn = 0 and the shear reference has no usable T_dyn (none, or a "
                                "combined value <= 0); accepted: give t_dyn > 0, or a reference file from `edwards fdt`");
  return t;
}

}  // namespace edwards
