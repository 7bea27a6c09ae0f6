#pragma once
// One exploration run: builds the scene and the plugins a validated config
// chooses, flies the robot until the stop rule, and writes the results folder.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "surfscout/config.hpp"
#include "surfscout/params.hpp"

namespace surfscout {

class PluginHost;

/// Largest seed: 2^53, so that every seed is exact in metrics.json (a double in JSON).
inline constexpr long long kMaxSeed = 1LL << 53;

/// The schema of a whole experiment config: seed, plugin_paths, the core
/// sections (scene, robot, run) and one plugin slot per interface in use.
ParamSpecs experimentSchema();

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress_bar = false;  // redraw one terminal line instead of log lines
  std::string config_text;    // the file as written, kept beside the results
};

struct RunOutcome {
  std::string terminated_by;  // "explored_fraction", "time_limit", "planner_done", ...
  double explored_free_fraction = 0;
  std::size_t collisions = 0;
};

/// A results folder that cannot be used: the message names the folder and why.
class ResultsFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A plugin failed during a run, by an exception that is not bad input
/// (ConfigError, ParamError, SceneError, RobotError, RegistryError pass through
/// unchanged): the message names the config slot, the plugin and the call,
/// e.g. "planner 'sbe': plan() threw: ...".
class PluginFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Checks, without creating anything, that results can be written to `dir`:
/// it is a writable folder, or its nearest existing ancestor is one, so that a
/// bad results folder fails before a run, not after it. Throws
/// ResultsFolderError when `dir` is empty, exists and is not a folder, or
/// cannot be created.
void checkResultsFolder(const std::filesystem::path& dir);

/// Checks options.out_dir first (ResultsFolderError). Throws
/// SceneError/RobotError/RegistryError for bad inputs found while building.
/// Results already written are never left half-written or mixed: the folder
/// is created or touched only once the run has ended, its old metrics.json (the mark of
/// a complete result) goes first and the new one is written last, and a
/// result file this run does not write (octomap.bt, low_confidence.ply) is
/// removed.
RunOutcome runExperiment(const LoadedConfig& config, const PluginHost& host,
                         const RunOptions& options);

/// Constructs every plugin the config chooses (map, sensor, collision,
/// surface, analysis, planner, and the plugins nested in their parameters)
/// without setting any up, so that rules across a plugin's parameters, which
/// its constructor checks (ParamError), fail at `surfscout validate` and before
/// a run starts rather than midway. Other exceptions become a PluginFailure
/// naming the config path and the plugin.
void constructPlugins(const LoadedConfig& config, const PluginHost& host);

/// What `surfscout validate` and a sweep check before anything runs:
/// constructPlugins, then the scene (mesh file, box, start; buildScene) and
/// the robot (URDF; loadRobot). Throws what those throw. What needs the
/// free-space ground truth (a start inside the structure, a box thinner than
/// one map cell) is left to the run.
void checkRunInputs(const LoadedConfig& config, const PluginHost& host);

/// Writes `text` to `file` through a temporary file and a rename, so readers
/// never see a half-written file.
void writeFileAtomically(const std::filesystem::path& file, const std::string& text);

/// Version and git revision of this build, e.g. "0.1.0 (a1b2c3d4e5f6)".
std::string versionString();
std::string gitRevision();

}  // namespace surfscout
