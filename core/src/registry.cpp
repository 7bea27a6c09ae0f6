#include "surfscout/registry.hpp"

#include <algorithm>

namespace surfscout {

const std::vector<std::string>& knownInterfaces() {
  static const std::vector<std::string> kInterfaces = {
      "collision_checker", "planner",       "sampler",     "sensor",
      "surface_analyzer",  "surface_model", "tour_solver", "volumetric_map"};
  return kInterfaces;
}

void Registry::addEntry(PluginInfo info, std::unique_ptr<FactoryBase> factory) {
  const auto& known = knownInterfaces();
  if (std::find(known.begin(), known.end(), info.interface) == known.end()) {
    throw RegistryError("unknown interface '" + info.interface + "' for plugin '" + info.name +
                        "'");
  }
  if (info.name.empty()) throw RegistryError("a " + info.interface + " plugin has an empty name");
  Key key{info.interface, info.name};
  if (entries_.count(key)) {
    throw RegistryError("duplicate " + info.interface + " plugin '" + info.name + "'");
  }
  entries_.emplace(std::move(key), Entry{std::move(info), std::move(factory)});
}

const Registry::Entry& Registry::lookup(const std::string& interface,
                                        const std::string& name) const {
  auto it = entries_.find(Key{interface, name});
  if (it == entries_.end()) {
    std::string known;
    for (const auto& n : names(interface)) known += (known.empty() ? "" : ", ") + n;
    throw RegistryError("unknown " + interface + " plugin '" + name +
                        "'; known: " + (known.empty() ? "(none loaded)" : known));
  }
  return it->second;
}

const PluginInfo* Registry::find(const std::string& interface, const std::string& name) const {
  auto it = entries_.find(Key{interface, name});
  return it == entries_.end() ? nullptr : &it->second.info;
}

std::vector<const PluginInfo*> Registry::list(const std::string& interface) const {
  std::vector<const PluginInfo*> out;
  for (const auto& [key, entry] : entries_) {
    if (interface.empty() || key.first == interface) out.push_back(&entry.info);
  }
  return out;
}

std::vector<std::string> Registry::names(const std::string& interface) const {
  std::vector<std::string> out;
  for (const auto* info : list(interface)) out.push_back(info->name);
  return out;
}

void Registry::merge(Registry&& other, const std::string& library) {
  for (const auto& [key, entry] : other.entries_) {
    if (auto it = entries_.find(key); it != entries_.end()) {
      throw RegistryError("duplicate " + key.first + " plugin '" + key.second +
                          "', already registered by " + it->second.info.library);
    }
  }
  for (auto& [key, entry] : other.entries_) {
    entry.info.library = library;
    entries_.emplace(key, std::move(entry));
  }
  other.entries_.clear();
}

}  // namespace surfscout
