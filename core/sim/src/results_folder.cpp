#include "surfscout/sim/results_folder.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "surfscout/sdk/ply.hpp"

namespace surfscout {

void checkResultsFolder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const std::string where = "results folder '" + dir.string() + "'";
  if (dir.empty()) throw ResultsFolderError("results folder: the path is empty");
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(dir, error)) && !fs::exists(dir, error)) {
    throw ResultsFolderError(where + ": a symbolic link to nothing");
  }
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error))
      throw ResultsFolderError(where + ": exists and is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
      throw ResultsFolderError(where + ": is not writable");
    }
    return;
  }
  fs::path ancestor = fs::absolute(dir, error).parent_path();
  while (!fs::exists(ancestor, error) && ancestor.has_relative_path()) {
    ancestor = ancestor.parent_path();
  }
  if (!fs::is_directory(ancestor, error)) {
    throw ResultsFolderError(where + ": cannot be created: '" + ancestor.string() +
                             "' is not a folder");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw ResultsFolderError(where + ": cannot be created: '" + ancestor.string() +
                             "' is not writable");
  }
}

void writeFileAtomically(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

void writeRunResults(const std::filesystem::path& dir, const RunResults& results) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) {
    throw ResultsFolderError("results folder '" + dir.string() +
                             "': cannot be created: " + error.message());
  }
  fs::remove(dir / "metrics.json");
  writeFileAtomically(dir / "trajectory.csv", results.trajectory_csv);
  writeFileAtomically(dir / "config.resolved.yaml", results.resolved_yaml);
  if (!results.config_text.empty()) writeFileAtomically(dir / "config.yaml", results.config_text);
  writeFileAtomically(dir / "planner_overlays.json", results.overlays_json);
  if (results.save_octomap) {
    const fs::path tmp = dir / ".octomap.bt.tmp";
    results.save_octomap(tmp);
    fs::rename(tmp, dir / "octomap.bt");
  } else {
    fs::remove(dir / "octomap.bt");
  }
  writeSurfacePly(dir / "surface.ply", *results.surface);
  if (results.scene_mesh_W) {
    // The whole structure, uncropped, in W: what `surfscout report` draws (docs/reports.md).
    writeMeshPly(dir / "scene_mesh.ply", *results.scene_mesh_W,
                 std::vector<Rgb>(results.scene_mesh_W->vertices.size(), Rgb{170, 170, 170}));
  }
  if (results.low_confidence) {
    writeSurfacePly(dir / "low_confidence.ply", *results.low_confidence);
  } else {
    fs::remove(dir / "low_confidence.ply");
  }
  if (results.config_text.empty()) fs::remove(dir / "config.yaml");
  writeFileAtomically(dir / "log.txt", results.log_text);
  writeFileAtomically(dir / "metrics.json", results.metrics_json);
}

}  // namespace surfscout
