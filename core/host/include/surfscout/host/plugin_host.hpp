#pragma once
// Loads plugin shared libraries and owns the registry they fill. A library that
// cannot be loaded (dlopen failure, missing symbol, wrong ABI version, throwing
// or duplicate registration) is recorded with its path and reason and the
// others still load. Libraries are never unloaded: plugin objects, vtables and
// std::function targets from them must stay valid until the process exits
// (class_loader's "unload while objects live" crash is impossible by design).

#include <filesystem>
#include <string>
#include <vector>

#include "surfscout/sdk/registry.hpp"

namespace surfscout {

struct LoadError {
  std::string path;
  std::string reason;
};

/// Not thread safe.
class PluginHost {
 public:
  /// Loads one library; returns false and records a LoadError on failure.
  bool loadLibrary(const std::filesystem::path& path);
  /// Loads every lib*.so in `dir` in name order. A missing or unreadable
  /// folder, or one without any lib*.so, is a LoadError.
  void loadDirectory(const std::filesystem::path& dir);
  /// The build's (or installation's) plugin folder, then each folder of
  /// SURFSCOUT_PLUGIN_PATH (colon-separated).
  void loadDefaultPaths();

  const Registry& registry() const { return registry_; }
  const std::vector<LoadError>& errors() const { return errors_; }
  const std::vector<std::string>& loadedLibraries() const { return loaded_; }

  /// <folder of libsurfscout_host.so>/surfscout/plugins.
  static std::filesystem::path defaultPluginDir();
  /// <folder of libsurfscout_host.so>/../share/surfscout (robots, data).
  static std::filesystem::path dataDir();

 private:
  Registry registry_;
  std::vector<LoadError> errors_;
  std::vector<std::string> loaded_;
};

}  // namespace surfscout
