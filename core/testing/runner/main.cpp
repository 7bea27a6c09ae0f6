// surfscout-conformance: runs the conformance suite of every plugin a library
// registers (or every plugin on the default paths), e.g.
//   surfscout-conformance --library build/lib/surfscout/plugins/libmy_plugin.so
// GoogleTest's own options (--gtest_filter=...) are passed on; any other
// argument is an error, so that a mistyped --library cannot quietly test the
// built-in plugins instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "surfscout/host/error_report.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/testing/suites.hpp"

namespace {

using surfscout::kExitBadInput;
using surfscout::kExitTestsFailed;
constexpr double kDefaultTimeoutS = 300;
constexpr const char* kUsage =
    "usage: surfscout-conformance [--library PATH]... [--timeout-s S] [--gtest_OPTION...]\n"
    "  --library PATH  test the plugins this shared library registers (repeatable);\n"
    "                  without it, every plugin on the default paths\n"
    "  --timeout-s S   fail the run when one test takes longer (default 300)\n";

// A plugin method that never returns would hang the whole run without a name
// on it: past the limit, this names the test and ends the process.
class Watchdog {
 public:
  explicit Watchdog(double limit_s)
      : limit_(std::chrono::duration<double>(limit_s)), thread_([this] { watch(); }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void started(std::string name) {
    std::lock_guard lock(mutex_);
    name_ = std::move(name);
    start_ = Clock::now();
    running_ = true;
  }
  void ended() {
    std::lock_guard lock(mutex_);
    running_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void watch() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      if (running_ && Clock::now() - start_ > limit_) {
        std::cerr << "surfscout-conformance: " << name_ << " still running after " << limit_.count()
                  << " s: a plugin method that never returns? (--timeout-s)" << std::endl;
        std::_Exit(kExitTestsFailed);
      }
      wake_.wait_for(lock, std::chrono::milliseconds(100));
    }
  }

  std::chrono::duration<double> limit_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool running_ = false;
  std::string name_;
  Clock::time_point start_;
  std::thread thread_;  // last: starts once the members above exist
};

// GoogleTest owns its listeners; this one only reports to the watchdog.
class WatchdogListener : public testing::EmptyTestEventListener {
 public:
  explicit WatchdogListener(Watchdog& watchdog) : watchdog_(watchdog) {}
  void OnTestStart(const testing::TestInfo& info) override {
    watchdog_.started(std::string(info.test_suite_name()) + "." + info.name());
  }
  void OnTestEnd(const testing::TestInfo&) override { watchdog_.ended(); }

 private:
  Watchdog& watchdog_;
};

int badInput(const std::string& message) {
  std::cerr << "surfscout-conformance: " << message << "\n" << kUsage;
  return kExitBadInput;
}

struct Arguments {
  std::vector<std::string> libraries;
  std::vector<char*> gtest_args;
  double timeout_s = kDefaultTimeoutS;
  bool help = false;
};

/// The command line, or the message of the first argument that is wrong.
std::variant<Arguments, std::string> parseArguments(int argc, char** argv) {
  Arguments args;
  args.gtest_args.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--timeout-s") {
      char* end = nullptr;
      args.timeout_s = i + 1 < argc ? std::strtod(argv[++i], &end) : 0;
      if (end == nullptr || *end != '\0' || !(args.timeout_s > 0) || args.timeout_s > 1e6) {
        return std::string("--timeout-s needs a number of seconds in (0, 1e6]");
      }
    } else if (arg == "--library") {
      if (i + 1 >= argc || std::string(argv[i + 1]).starts_with("--")) {
        return std::string("--library needs a path");
      }
      args.libraries.emplace_back(argv[++i]);
    } else if (arg.starts_with("--library=")) {
      args.libraries.push_back(arg.substr(std::string("--library=").size()));
      if (args.libraries.back().empty()) return std::string("--library needs a path");
    } else if (arg.starts_with("--gtest_")) {
      args.gtest_args.push_back(argv[i]);
    } else if (arg == "--help" || arg == "-h") {
      args.help = true;
      return args;
    } else {
      return "unknown argument '" + arg + "'";
    }
  }
  return args;
}

/// The libraries under test load first; the default paths then provide the
/// collaborators their plugins may build (a planner's sampler, say). A
/// library already loaded is not loaded twice. Returns the canonical paths
/// of the libraries under test, or nullopt after naming one that does not
/// load or clashes with a default library.
std::optional<std::vector<std::string>> loadPlugins(surfscout::PluginHost& host,
                                                    const std::vector<std::string>& libraries) {
  std::vector<std::string> under_test;
  for (const auto& library : libraries) {
    if (!host.loadLibrary(library)) {
      std::cerr << "surfscout-conformance: cannot load " << library << ": "
                << host.errors().back().reason << "\n";
      return std::nullopt;
    }
    under_test.push_back(host.loadedLibraries().back());
  }
  // `surfscout run` loads the default paths first, so a plugin of a library
  // under test that a default library also registers would be refused there.
  if (!under_test.empty()) {
    surfscout::PluginHost defaults;
    defaults.loadDefaultPaths();
    for (const auto* info : host.registry().list()) {
      const auto* other = defaults.registry().find(info->interface, info->name);
      if (other != nullptr && other->library != info->library) {
        std::cerr << "surfscout-conformance: " << info->interface << " plugin '" << info->name
                  << "' of " << info->library << " is also registered by " << other->library
                  << " on the default paths; surfscout would refuse this library: rename the "
                     "plugin\n";
        return std::nullopt;
      }
    }
  }
  host.loadDefaultPaths();
  for (const auto& e : host.errors()) {
    std::cerr << "surfscout-conformance: note: cannot load " << e.path << ": " << e.reason << "\n";
  }
  return under_test;
}

/// Registers the suite of every plugin under test (all of them when none is
/// named); returns how many, or -1 after naming a plugin without a suite.
int registerSuites(const surfscout::PluginHost& host, const std::vector<std::string>& under_test) {
  int suites = 0;
  for (const auto* info : host.registry().list()) {
    const bool selected = under_test.empty() || std::find(under_test.begin(), under_test.end(),
                                                          info->library) != under_test.end();
    if (!selected) continue;
    if (!surfscout::conformance::registerSuite(host.registry(), *info)) {
      std::cerr << "surfscout-conformance: no suite for interface '"
                << info->interface << "' (plugin " << info->name << ")\n";
      return -1;
    }
    ++suites;
  }
  return suites;
}

}  // namespace

int main(int argc, char** argv) {
  auto parsed = parseArguments(argc, argv);
  if (const auto* message = std::get_if<std::string>(&parsed)) return badInput(*message);
  Arguments& args = std::get<Arguments>(parsed);
  if (args.help) {
    std::cout << kUsage;
    return 0;
  }
  surfscout::PluginHost host;
  const auto under_test = loadPlugins(host, args.libraries);
  if (!under_test) return kExitBadInput;
  const int suites = registerSuites(host, *under_test);
  if (suites < 0) return kExitBadInput;
  if (suites == 0) {
    std::cerr << "surfscout-conformance: no plugins registered, nothing to test\n";
    return kExitBadInput;
  }
  int gtest_argc = static_cast<int>(args.gtest_args.size());
  args.gtest_args.push_back(nullptr);  // argv[argc] must be null
  testing::InitGoogleTest(&gtest_argc, args.gtest_args.data());
  Watchdog watchdog(args.timeout_s);
  testing::UnitTest::GetInstance()->listeners().Append(new WatchdogListener(watchdog));
  const int result = RUN_ALL_TESTS();
  // A --gtest_filter that selects nothing would otherwise pass.
  if (result == 0 && testing::UnitTest::GetInstance()->test_to_run_count() == 0) {
    std::cerr << "surfscout-conformance: the filter selected no test\n";
    return kExitBadInput;
  }
  return result;
}
