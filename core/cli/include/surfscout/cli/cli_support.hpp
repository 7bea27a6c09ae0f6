#pragma once
// What the surfscout subcommands share: plugin loading (for commands that
// print to stdout, and for experiment configs with their --set overrides) and
// number checks for flags. Errors and exit codes are the host's
// (surfscout/host/error_report.hpp), message formats the SDK's (format.hpp).
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/host/error_report.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/registry.hpp"
#include "surfscout/sim/experiment_schema.hpp"

namespace surfscout::cli {

/// host.loadDefaultPaths() with the process's stdout sent to stderr: a plugin
/// that prints while it registers must not corrupt what a command writes to
/// stdout as JSON (`plugins --json`, `tour`).
inline void loadDefaultPathsOffStdout(PluginHost& host) {
  std::fflush(stdout);
  std::cout.flush();
  const int saved = ::dup(STDOUT_FILENO);
  if (saved < 0 || ::dup2(STDERR_FILENO, STDOUT_FILENO) < 0) {
    if (saved >= 0) ::close(saved);
    host.loadDefaultPaths();
    return;
  }
  host.loadDefaultPaths();
  std::fflush(stdout);
  std::cout.flush();
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
}

/// The default plugin paths (the built-in folder, SURFSCOUT_PLUGIN_PATH)
/// loaded cleanly, or a RegistryError naming every library that did not: a
/// config must not quietly get another plugin of the name it asks for.
inline void requireCleanLoad(const PluginHost& host) {
  if (host.errors().empty()) return;
  std::string message =
      "cannot load the plugin paths (the built-in folder and "
      "SURFSCOUT_PLUGIN_PATH); fix or remove:";
  for (const auto& e : host.errors()) message += "\n  " + e.path + ": " + e.reason;
  throw RegistryError(message);
}

/// An experiment config as `validate` and `run` read it: the default plugin
/// paths loaded into `host` (cleanly, or a RegistryError), then `file` with
/// its --set overrides and the --seed last, validated against the schema.
inline LoadedConfig loadExperimentConfig(PluginHost& host, const std::string& file,
                                         const std::vector<std::string>& sets,
                                         std::optional<long long> seed,
                                         PluginLoading loading = PluginLoading::kLoad) {
  if (loading == PluginLoading::kLoad) {
    host.loadDefaultPaths();
    requireCleanLoad(host);
  }
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parseOverride(s));
  if (seed) overrides.push_back({"seed", std::to_string(*seed)});
  return loadConfig(file, overrides, experimentSchema(), host, loading);
}

/// CLI11 check: a whole number in [min, max], written in digits. CLI11's own
/// integer parsing wraps "-3" into an unsigned and saturates on overflow.
inline CLI::Validator integerIn(unsigned long long min, unsigned long long max) {
  const std::string rule =
      "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, rule](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return rule + ", got '" + text + "'";
        }
        errno = 0;
        const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE || value < min || value > max) return rule + ", got " + text;
        return "";
      },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

/// CLI11 check: a finite number > 0 (CLI::PositiveNumber lets NaN through).
inline CLI::Validator positiveFinite() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(value) || !(value > 0)) {
          return "expected a finite number > 0, got '" + text + "'";
        }
        return "";
      },
      "NUMBER > 0");
}

}  // namespace surfscout::cli
