#pragma once
#include <concepts>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <stdexcept>

#include "edwards/observables/archive.hpp"
#include "edwards/observables/observable.hpp"

namespace edwards {

// Any observable behind one type, so the CLI can choose observables at run time. One virtual
// call per sample, never per grain or contact. Move-only; the held observable stays at one
// address, so a pointer from get_if() remains valid while the wrapper lives.
class any_observable {
 public:
  template <observable O>
    requires(!std::same_as<std::remove_cvref_t<O>, any_observable>)
  any_observable(O o) : self_(std::make_unique<model<O>>(std::move(o))) {}  // NOLINT: implicit on purpose

  void sample(const observation& obs) { self_->sample(obs); }
  void reset() { self_->reset(); }
  [[nodiscard]] std::string name() const { return self_->name(); }
  [[nodiscard]] std::vector<series> result() const { return self_->result(); }
  // Forwards to a multi_origin_observable and returns true; false for any other observable.
  bool add_origin(const observation& obs) { return self_->add_origin(obs); }
  // Forwards to a saveable observable; any other throws std::logic_error naming it.
  void save(archive& a, const std::string& key) const { self_->save(a, key); }
  void restore(const archive& a, const std::string& key) { self_->restore(a, key); }

  // The held observable if it is an O, else null.
  template <class O>
  [[nodiscard]] O* get_if() {
    auto* m = dynamic_cast<model<O>*>(self_.get());
    return m ? &m->value : nullptr;
  }
  template <class O>
  [[nodiscard]] const O* get_if() const {
    const auto* m = dynamic_cast<const model<O>*>(self_.get());
    return m ? &m->value : nullptr;
  }

 private:
  struct interface {
    virtual ~interface() = default;
    virtual void sample(const observation& obs) = 0;
    virtual void reset() = 0;
    [[nodiscard]] virtual std::string name() const = 0;
    [[nodiscard]] virtual std::vector<series> result() const = 0;
    virtual bool add_origin(const observation& obs) = 0;
    virtual void save(archive& a, const std::string& key) const = 0;
    virtual void restore(const archive& a, const std::string& key) = 0;
  };
  template <class O>
  struct model final : interface {
    explicit model(O o) : value(std::move(o)) {}
    void sample(const observation& obs) override { value.sample(obs); }
    void reset() override { value.reset(); }
    [[nodiscard]] std::string name() const override { return value.name(); }
    [[nodiscard]] std::vector<series> result() const override { return value.result(); }
    bool add_origin(const observation& obs) override {
      if constexpr (multi_origin_observable<O>) {
        value.add_origin(obs);
        return true;
      } else {
        return false;
      }
    }
    void save(archive& a, const std::string& key) const override {
      if constexpr (saveable<O>) value.save(a, key);
      else throw std::logic_error("observable '" + value.name() + "' cannot be checkpointed (no save/restore)");
    }
    void restore(const archive& a, const std::string& key) override {
      if constexpr (saveable<O>) value.restore(a, key);
      else throw std::logic_error("observable '" + value.name() + "' cannot be checkpointed (no save/restore)");
    }
    O value;
  };
  std::unique_ptr<interface> self_;
};

static_assert(observable<any_observable>);

}  // namespace edwards
