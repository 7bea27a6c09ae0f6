#pragma once
// Typed plugin registry keyed by (interface, name). Each interface class names
// itself with `static constexpr const char* kInterfaceName`; add<I>() stores a
// factory under I's key and create<I>() only ever reads entries stored under the
// same key, so the downcast of the type-erased factory is checked by
// construction (no dynamic_cast across library boundaries).

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/params.hpp"

namespace surfscout {

/// An unknown plugin name, a library that does not load, a registration
/// that cannot work: the message names the plugin or library and the rule.
class RegistryError : public InputError {
 public:
  explicit RegistryError(const std::string& message) : InputError("plugin error", message) {}
};

/// The interfaces plugins can implement (the headers in surfscout/interfaces/).
const std::vector<std::string>& knownInterfaces();

struct PluginInfo {
  std::string interface;
  std::string name;
  std::string doc;
  ParamSpecs params;
  std::string library;  // path of the shared library that registered it
};

/// Not thread safe: fill it at start-up, then only read.
class Registry {
 public:
  /// Registers plugin `name` of interface I. Throws RegistryError on an unknown
  /// interface, a name that is not letters, digits and '_', a duplicate name, or
  /// a nested plugin parameter of an unknown interface or defaulting to the
  /// plugin itself (ParamSpecs' builders have already thrown ParamError on an
  /// ill-formed parameter).
  template <class I>
  void add(std::string name, std::string doc, ParamSpecs params,
           std::function<std::unique_ptr<I>(const ParamSet&)> factory) {
    add<I>(std::move(name), std::move(doc), std::move(params),
           [make = std::move(factory)](const ParamSet& p, const Registry&) { return make(p); });
  }

  /// As above for plugins that build nested plugins of their own (a
  /// ParamSpecs::plugin parameter) at construction: the factory also gets the
  /// registry that create() is called on, which holds every loaded plugin. The
  /// registry passed to SURFSCOUT_PLUGIN is a staging one that is gone once the
  /// library is registered, so a factory must not capture it.
  template <class I>
  void add(std::string name, std::string doc, ParamSpecs params,
           std::function<std::unique_ptr<I>(const ParamSet&, const Registry&)> factory) {
    if (!factory)
      throw RegistryError(std::string(I::kInterfaceName) + " plugin '" + name + "': no factory");
    auto typed = std::make_unique<TypedFactory<I>>();
    typed->make = std::move(factory);
    addEntry(PluginInfo{I::kInterfaceName, std::move(name), std::move(doc), std::move(params), ""},
             std::move(typed));
  }

  /// Builds plugin `choice.type` of interface I from validated parameters.
  /// Throws RegistryError naming the known plugins of I when the name is unknown,
  /// and naming the plugin and its library when its factory returns null.
  template <class I>
  std::unique_ptr<I> create(const PluginChoice& choice) const {
    const Entry& entry = lookup(I::kInterfaceName, choice.type);
    const auto& typed = static_cast<const TypedFactory<I>&>(*entry.factory);
    auto made = typed.make(*choice.params, *this);
    if (!made) throwNullFactory(entry.info);
    return made;
  }

  /// nullptr when absent.
  const PluginInfo* find(const std::string& interface, const std::string& name) const;
  /// Sorted by (interface, name); all interfaces when `interface` is empty.
  std::vector<const PluginInfo*> list(const std::string& interface = "") const;
  std::vector<std::string> names(const std::string& interface) const;
  std::size_t size() const { return entries_.size(); }

  /// Moves every entry of `other` into this registry, stamping `library`.
  /// All-or-nothing: on a duplicate nothing is merged and RegistryError is thrown.
  void merge(Registry&& other, const std::string& library);

 private:
  struct FactoryBase {
    virtual ~FactoryBase() = default;
  };
  template <class I>
  struct TypedFactory : FactoryBase {
    std::function<std::unique_ptr<I>(const ParamSet&, const Registry&)> make;
  };
  struct Entry {
    PluginInfo info;
    std::unique_ptr<FactoryBase> factory;
  };
  using Key = std::pair<std::string, std::string>;

  void addEntry(PluginInfo info, std::unique_ptr<FactoryBase> factory);
  [[noreturn]] static void throwNullFactory(const PluginInfo& info);
  const Entry& lookup(const std::string& interface, const std::string& name) const;

  std::map<Key, Entry> entries_;
};

}  // namespace surfscout
