#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "edwards/observables/any_observable.hpp"

namespace edwards {

// The observables of a run, chosen at run time: sample() forwards to all in order, result()
// concatenates their series. It is itself an observable, so a run loop takes one set.
class observable_set {
 public:
  // Adds an observable and returns it, for direct access (add_origin, per_origin, ...).
  template <observable O>
    requires(!std::same_as<std::remove_cvref_t<O>, any_observable>)
  O& add(O o) {
    items_.emplace_back(std::move(o));
    return *items_.back().get_if<O>();
  }
  any_observable& add(any_observable o) {
    items_.push_back(std::move(o));
    return items_.back();
  }

  void sample(const observation& obs) {
    for (auto& o : items_) o.sample(obs);
  }
  void reset() {
    for (auto& o : items_) o.reset();
  }
  // The members' names, comma separated.
  [[nodiscard]] std::string name() const {
    std::string out;
    for (const auto& o : items_) {
      if (!out.empty()) out += ',';
      out += o.name();
    }
    return out;
  }
  [[nodiscard]] std::vector<series> result() const {
    std::vector<series> out;
    for (const auto& o : items_) {
      auto r = o.result();
      out.insert(out.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
    }
    return out;
  }
  // Takes obs as a time origin in every member that has origins; returns how many did.
  std::size_t add_origin(const observation& obs) {
    std::size_t n = 0;
    for (auto& o : items_) n += o.add_origin(obs) ? 1 : 0;
    return n;
  }

  // Every member under key.<index>; restore expects the same members in the same order.
  void save(archive& a, const std::string& key) const {
    for (std::size_t k = 0; k < items_.size(); ++k) {
      const auto at = key + "." + std::to_string(k);
      a.put(at + ".observable", items_[k].name());
      items_[k].save(a, at);
    }
  }
  void restore(const archive& a, const std::string& key) {
    for (std::size_t k = 0; k < items_.size(); ++k) {
      const auto at = key + "." + std::to_string(k);
      if (a.string(at + ".observable") != items_[k].name())
        throw std::invalid_argument("archive: '" + at + "' holds observable '" + a.string(at + ".observable") +
                                    "'; expected '" + items_[k].name() + "'");
      items_[k].restore(a, at);
    }
  }

  [[nodiscard]] std::size_t size() const { return items_.size(); }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  any_observable& operator[](std::size_t k) { return items_.at(k); }
  const any_observable& operator[](std::size_t k) const { return items_.at(k); }
  // The first member that is an O, else null.
  template <class O>
  [[nodiscard]] O* find() {
    for (auto& o : items_)
      if (auto* p = o.get_if<O>()) return p;
    return nullptr;
  }
  template <class O>
  [[nodiscard]] const O* find() const {
    for (const auto& o : items_)
      if (const auto* p = o.get_if<O>()) return p;
    return nullptr;
  }

 private:
  std::vector<any_observable> items_;
};

static_assert(observable<observable_set>);

}  // namespace edwards
