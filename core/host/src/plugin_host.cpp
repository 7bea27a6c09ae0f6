#include "surfscout/host/plugin_host.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "surfscout/sdk/plugin_api.hpp"

namespace surfscout {
namespace {

using AbiVersionFn = int (*)();
using RegisterFn = void (*)(Registry&);

std::filesystem::path hostLibraryDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&hostLibraryDir), &info) == 0 || !info.dli_fname) {
    return std::filesystem::current_path();
  }
  return std::filesystem::canonical(info.dli_fname).parent_path();
}

}  // namespace

std::filesystem::path PluginHost::defaultPluginDir() {
  return hostLibraryDir() / "surfscout" / "plugins";
}

std::filesystem::path PluginHost::dataDir() {
  return hostLibraryDir().parent_path() / "share" / "surfscout";
}

bool PluginHost::loadLibrary(const std::filesystem::path& path) {
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string where = ec ? path.string() : canonical.string();
  auto fail = [&](std::string reason) {
    errors_.push_back(LoadError{where, std::move(reason)});
    return false;
  };
  if (std::find(loaded_.begin(), loaded_.end(), where) != loaded_.end()) return true;
  // RTLD_LOCAL keeps each plugin's symbols private; the handle is deliberately
  // never closed (see the header).
  void* handle = dlopen(where.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* reason = dlerror();
    return fail(std::string("dlopen failed: ") + (reason ? reason : "unknown error"));
  }
  auto abi = reinterpret_cast<AbiVersionFn>(dlsym(handle, "surfscout_plugin_abi_version"));
  if (!abi) return fail("missing symbol surfscout_plugin_abi_version (not a surfscout plugin?)");
  if (const int version = abi(); version != kPluginAbiVersion) {
    return fail("ABI version " + std::to_string(version) + " does not match the core's " +
                std::to_string(kPluginAbiVersion) + "; rebuild the plugin against this SDK");
  }
  auto register_fn = reinterpret_cast<RegisterFn>(dlsym(handle, "surfscout_register_plugins"));
  if (!register_fn) return fail("missing symbol surfscout_register_plugins");
  Registry staged;
  try {
    register_fn(staged);
    registry_.merge(std::move(staged), where);
  } catch (const std::exception& e) {
    return fail(std::string("registration failed: ") + e.what());
  } catch (...) {
    return fail("registration failed: unknown exception");
  }
  loaded_.push_back(where);
  return true;
}

void PluginHost::loadDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    errors_.push_back(LoadError{dir.string(), std::filesystem::exists(dir, ec)
                                                  ? "is a file, not a plugin folder"
                                                  : "plugin folder does not exist"});
    return;
  }
  std::vector<std::filesystem::path> libraries;
  std::vector<std::string> skipped;  // shared objects the lib*.so rule leaves out
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const auto name = entry.path().filename().string();
    std::error_code unreadable;  // an entry that cannot be stat'ed is no library
    const bool regular = entry.is_regular_file(unreadable);
    if (regular && name.starts_with("lib") && entry.path().extension() == ".so") {
      libraries.push_back(entry.path());
    } else if (regular &&
               (entry.path().extension() == ".so" || name.find(".so.") != std::string::npos)) {
      skipped.push_back(name);
    }
  }
  if (ec) {
    errors_.push_back(LoadError{dir.string(), "cannot list the folder: " + ec.message()});
    return;
  }
  // A folder named as a plugin path that yields nothing is a mistake the user
  // would otherwise only meet as "unknown plugin".
  if (libraries.empty()) {
    std::sort(skipped.begin(), skipped.end());
    std::string reason = "no plugin library (lib*.so) in this folder";
    if (!skipped.empty()) {
      reason += "; not loaded, as the name does not match:";
      for (const auto& name : skipped) reason += " " + name;
    }
    errors_.push_back(LoadError{dir.string(), reason});
    return;
  }
  std::sort(libraries.begin(), libraries.end());
  for (const auto& library : libraries) loadLibrary(library);
}

void PluginHost::loadDefaultPaths() {
  loadDirectory(defaultPluginDir());
  if (const char* extra = std::getenv("SURFSCOUT_PLUGIN_PATH")) {
    std::stringstream paths(extra);
    std::string dir;
    while (std::getline(paths, dir, ':')) {
      if (!dir.empty()) loadDirectory(dir);
    }
  }
}

}  // namespace surfscout
