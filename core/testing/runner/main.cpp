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
#include <string>
#include <thread>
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

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> libraries;
  std::vector<char*> gtest_args{argv[0]};
  double timeout_s = kDefaultTimeoutS;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--timeout-s") {
      char* end = nullptr;
      timeout_s = i + 1 < argc ? std::strtod(argv[++i], &end) : 0;
      if (end == nullptr || *end != '\0' || !(timeout_s > 0) || timeout_s > 1e6) {
        return badInput("--timeout-s needs a number of seconds in (0, 1e6]");
      }
    } else if (arg == "--library") {
      if (i + 1 >= argc || std::string(argv[i + 1]).starts_with("--")) {
        return badInput("--library needs a path");
      }
      libraries.emplace_back(argv[++i]);
    } else if (arg.starts_with("--library=")) {
      libraries.push_back(arg.substr(std::string("--library=").size()));
      if (libraries.back().empty()) return badInput("--library needs a path");
    } else if (arg.starts_with("--gtest_")) {
      gtest_args.push_back(argv[i]);
    } else if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    } else {
      return badInput("unknown argument '" + arg + "'");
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
      return kExitBadInput;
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
        return kExitBadInput;
      }
    }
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
      return kExitBadInput;
    }
  }
  if (suites == 0) {
    std::cerr << "surfscout-conformance: no plugins registered, nothing to test\n";
    return kExitBadInput;
  }
  int gtest_argc = static_cast<int>(gtest_args.size());
  gtest_args.push_back(nullptr);  // argv[argc] must be null
  testing::InitGoogleTest(&gtest_argc, gtest_args.data());
  Watchdog watchdog(timeout_s);
  testing::UnitTest::GetInstance()->listeners().Append(new WatchdogListener(watchdog));
  const int result = RUN_ALL_TESTS();
  // A --gtest_filter that selects nothing would otherwise pass.
  if (result == 0 && testing::UnitTest::GetInstance()->test_to_run_count() == 0) {
    std::cerr << "surfscout-conformance: the filter selected no test\n";
    return kExitBadInput;
  }
  return result;
}
