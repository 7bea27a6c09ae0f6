// surfscout-conformance: runs the conformance suite of every plugin a library
// registers (or every plugin on the default paths), e.g.
//   surfscout-conformance --library build/lib/surfscout/plugins/libmy_plugin.so
// Other arguments go to GoogleTest (--gtest_filter=...).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "surfscout/conformance/suites.hpp"
#include "surfscout/plugin_host.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> libraries;
  std::vector<char*> gtest_args{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--library") == 0 && i + 1 < argc) {
      libraries.emplace_back(argv[++i]);
    } else {
      gtest_args.push_back(argv[i]);
    }
  }
  // The libraries under test load first; the default paths then provide the
  // collaborators their plugins may build (a planner's sampler, say). A
  // library already loaded is not loaded twice.
  surfscout::PluginHost host;
  std::vector<std::string> under_test;
  for (const auto& library : libraries) {
    if (!host.loadLibrary(library)) {
      std::cerr << "surfscout-conformance: cannot load " << library << ": "
                << host.errors().back().reason << "\n";
      return 2;
    }
    under_test.push_back(host.loadedLibraries().back());
  }
  host.loadDefaultPaths();
  for (const auto& e : host.errors()) {
    std::cerr << "surfscout-conformance: note: cannot load " << e.path << ": " << e.reason << "\n";
  }

  int suites = 0;
  for (const auto* info : host.registry().list()) {
    const bool selected = under_test.empty() || std::find(under_test.begin(), under_test.end(),
                                                          info->library) != under_test.end();
    if (!selected) continue;
    if (surfscout::conformance::registerSuite(host.registry(), *info)) {
      ++suites;
    } else {
      std::cerr << "surfscout-conformance: no suite for interface '"
                << info->interface << "' (plugin " << info->name << ")\n";
      return 2;
    }
  }
  if (suites == 0) {
    std::cerr << "surfscout-conformance: no plugins registered, nothing to test\n";
    return 2;
  }
  int gtest_argc = static_cast<int>(gtest_args.size());
  gtest_args.push_back(nullptr);  // argv[argc] must be null
  testing::InitGoogleTest(&gtest_argc, gtest_args.data());
  return RUN_ALL_TESTS();
}
