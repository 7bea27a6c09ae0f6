#pragma once
// A run's results folder: checked before the run, written only when it ends,
// each file through a temporary file and a rename.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// A results folder that cannot be used: the message names the folder and why.
class ResultsFolderError : public InputError {
 public:
  explicit ResultsFolderError(const std::string& message) : InputError("--out", message) {}
};

/// Checks, without creating anything, that results can be written to `dir`:
/// it is a writable folder, or its nearest existing ancestor is one, so that a
/// bad results folder fails before a run, not after it. Throws
/// ResultsFolderError when `dir` is empty, exists and is not a folder, or
/// cannot be created.
void checkResultsFolder(const std::filesystem::path& dir);

/// Writes `text` to `file` through a temporary file and a rename, so readers
/// never see a half-written file.
void writeFileAtomically(const std::filesystem::path& file, const std::string& text);

/// What one run leaves in its results folder, gathered before the folder is
/// touched (so that a plugin failing while the results are gathered leaves an
/// earlier run's results as they were).
struct RunResults {
  std::string metrics_json;    // metrics.json: written last, the mark of a complete result
  std::string trajectory_csv;  // trajectory.csv, header included
  std::string resolved_yaml;   // config.resolved.yaml
  std::string config_text;     // config.yaml as written; empty: none
  std::string overlays_json;   // planner_overlays.json
  std::string log_text;        // log.txt
  const std::vector<SurfacePoint>* surface = nullptr;       // surface.ply; required, not owned
  std::optional<std::vector<SurfacePoint>> low_confidence;  // low_confidence.ply; none: none
  const TriangleMesh* scene_mesh_W = nullptr;               // scene_mesh.ply; not owned
  /// Writes octomap.bt's content to the path given (a temporary file); empty: none.
  std::function<void(const std::filesystem::path&)> save_octomap;
};

/// Writes `results` into `dir`, creating it when missing. The old
/// metrics.json goes first and the new one is written last, so the folder
/// never passes for a complete result while it is being written; a result
/// file this run does not write (config.yaml, octomap.bt, low_confidence.ply)
/// is removed, so that nothing of an earlier run stays mixed in. Throws
/// ResultsFolderError when the folder cannot be created.
void writeRunResults(const std::filesystem::path& dir, const RunResults& results);

}  // namespace surfscout
