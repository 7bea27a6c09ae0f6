#pragma once
// Sweep files (YAML, docs/experiments.md) -> Sweep. A sweep file is validated
// as a whole like an experiment config: every problem is reported at once as a
// Diagnostic naming file, line, column, key, value and rule.

#include <filesystem>
#include <string>

#include "surfscout/experiments/sweep.hpp"

namespace surfscout {

class PluginHost;

/// Reads and validates a sweep file; resolves the config pattern against the
/// file's folder and checks that every config file exists. Throws ConfigError
/// listing every problem.
Sweep loadSweep(const std::filesystem::path& file);

/// Same for an in-memory text (tests); `base_dir` stands for the file's folder.
Sweep loadSweepText(const std::string& text, const std::string& source_name,
                    const std::filesystem::path& base_dir);

/// Validates each distinct config of the sweep with its overrides, so a bad
/// `set` fails before any run starts. Diagnostics about a `set` or variant
/// value point at its line in the sweep file. Throws ConfigError.
void validateSweepConfigs(const Sweep& sweep, PluginHost& host);

}  // namespace surfscout
