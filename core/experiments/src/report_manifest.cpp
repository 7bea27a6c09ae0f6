#include "surfscout/experiments/report_manifest.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "surfscout/experiments/sweep_plan.hpp"
#include "surfscout/experiments/sweep_runs.hpp"
#include "surfscout/sdk/errors.hpp"
#include "surfscout/sdk/files.hpp"
#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/ply.hpp"
#include "surfscout/sdk/types.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kTrajectoryHeader = "t_s,x_m,y_m,z_m,yaw_rad";

// A metrics value is a number, or null where the metric is undefined (NaN in
// the run, e.g. observable coverage when nothing is observable). Times,
// lengths and shares have the ranges a run can give: a coverage of 7.5 is a
// broken file, not a result to plot.
enum class Kind { kNonNegative, kFractionOrNull, kCount, kString };

void requireKey(const json& object, const std::string& key, Kind kind, const std::string& where) {
  if (!object.contains(key)) throw InputError(where + ": missing key '" + key + "'");
  const json& value = object.at(key);
  const auto number = [&] { return value.is_number() ? value.get<double>() : -1.0; };
  bool ok = false;
  const char* expected = "";
  switch (kind) {
    case Kind::kNonNegative:
      ok = number() >= 0;
      expected = "a non-negative number";
      break;
    case Kind::kFractionOrNull:
      ok = value.is_null() || (number() >= 0 && number() <= 1);
      expected = "a number in [0, 1] or null";
      break;
    case Kind::kCount:
      ok = value.is_number_unsigned();
      expected = "a non-negative integer";
      break;
    case Kind::kString:
      ok = value.is_string();
      expected = "a string";
      break;
  }
  if (!ok) {
    throw InputError(where + ": key '" + key + "' = " + value.dump() + ": must be " + expected);
  }
}

Vec3 point3(const json& object, const std::string& key, const std::string& where) {
  if (!object.contains(key)) throw InputError(where + ": missing key '" + key + "'");
  const json& value = object.at(key);
  if (!value.is_array() || value.size() != 3 ||
      !std::all_of(value.begin(), value.end(), [](const json& v) { return v.is_number(); })) {
    throw InputError(where + ": key '" + key + "' = " + value.dump() + ": must be 3 numbers");
  }
  return Vec3(value[0].get<double>(), value[1].get<double>(), value[2].get<double>());
}

/// The JSON in `file`; InputError naming the file when it cannot be read or parsed.
json readJsonFile(const fs::path& file) {
  const std::string text = readFileLimited(file, kMaxStreamBytes, "JSON file");
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number no double holds (1e999).
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
}

/// "modes" (optional: runs before it was recorded have none): per mode,
/// non-negative figures; new surface may be negative (a model can drop a
/// spurious crossing).
void validateModes(const json& metrics, const std::string& where) {
  if (!metrics.contains("modes")) return;
  const json& modes = metrics.at("modes");
  if (!modes.is_object()) throw InputError(where + ": key 'modes' must be an object");
  for (const auto& mode : modes.items()) {
    const std::string at = where + ": modes." + mode.key();
    if (!mode.value().is_object()) throw InputError(at + " must be an object");
    for (const char* key : {"path_m", "time_s", "yaw_limited_s"})
      requireKey(mode.value(), key, Kind::kNonNegative, at);
    for (const char* key : {"legs", "reversals"}) requireKey(mode.value(), key, Kind::kCount, at);
    if (!mode.value().contains("new_surface_m2") || !mode.value().at("new_surface_m2").is_number())
      throw InputError(at + ": key 'new_surface_m2' must be a number");
  }
}

/// The keys the report shows, with their types; returns the box.
Aabb validateMetrics(const json& metrics, const fs::path& file) {
  const std::string where = file.string();
  if (!metrics.is_object()) throw InputError(where + ": must hold a JSON object");
  for (const char* key : {"completion_time_s", "path_length_m", "wall_time_s"})
    requireKey(metrics, key, Kind::kNonNegative, where);
  for (const char* key :
       {"surface_coverage", "observable_coverage", "avg_confidence", "explored_free_fraction"})
    requireKey(metrics, key, Kind::kFractionOrNull, where);
  for (const char* key : {"collisions", "seed"}) requireKey(metrics, key, Kind::kCount, where);
  for (const char* key : {"terminated_by", "planner", "git_revision"})
    requireKey(metrics, key, Kind::kString, where);

  const json& histogram = metrics.value("confidence_histogram", json());
  if (!histogram.is_array() || histogram.empty() ||
      !std::all_of(histogram.begin(), histogram.end(),
                   [](const json& v) { return v.is_number() && v.get<double>() >= 0; })) {
    throw InputError(where + ": key 'confidence_histogram' = " + histogram.dump() +
                     ": must be a non-empty list of non-negative counts");
  }
  const json& curve = metrics.value("coverage_curve", json());
  if (!curve.is_array()) throw InputError(where + ": key 'coverage_curve' must be a list");
  double previous_s = 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const std::string at = where + ": coverage_curve[" + std::to_string(i) + "]";
    if (!curve[i].is_object()) throw InputError(at + " must be an object");
    requireKey(curve[i], "t_s", Kind::kNonNegative, at);
    // Every curve besides time, path length and the ground truth's size is a
    // share the report plots on [0, 1].
    for (const auto& item : curve[i].items()) {
      const bool amount = item.key() == "t_s" || item.key() == "path_length_m" ||
                          item.key() == "ground_truth_points";
      requireKey(curve[i], item.key(), amount ? Kind::kNonNegative : Kind::kFractionOrNull, at);
    }
    const double t_s = curve[i].at("t_s").get<double>();
    if (t_s < previous_s) {
      throw InputError(at + ": t_s = " + formatNumber(t_s) + " must not precede the previous " +
                       formatNumber(previous_s));
    }
    previous_s = t_s;
  }
  validateModes(metrics, where);
  const json& cpu = metrics.value("cpu_time_s", json());
  if (!cpu.is_object()) throw InputError(where + ": key 'cpu_time_s' must be an object");
  for (const auto& item : cpu.items())
    requireKey(cpu, item.key(), Kind::kNonNegative, where + ": cpu_time_s");
  if (!metrics.contains("scene") || !metrics.at("scene").is_object()) {
    throw InputError(where + ": key 'scene' must be an object");
  }
  const json& scene = metrics.at("scene");
  requireKey(scene, "name", Kind::kString, where + ": scene");
  const Aabb box{point3(scene, "box_min_m", where + ": scene"),
                 point3(scene, "box_max_m", where + ": scene")};
  if (!box.min.allFinite() || !box.max.allFinite() || !(box.min.array() < box.max.array()).all()) {
    throw InputError(where + ": scene: box_min_m must be below box_max_m on every axis");
  }
  return box;
}

void validateTrajectory(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read");
  std::string line;
  if (!std::getline(in, line) || line != kTrajectoryHeader) {
    throw InputError(file.string() + ":1: header must be '" + kTrajectoryHeader + "'");
  }
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    std::string field;
    int count = 0;
    bool numeric = true;
    while (std::getline(fields, field, ',')) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      numeric = numeric && !field.empty() && *end == '\0' && std::isfinite(value);
      ++count;
    }
    if (count != 5 || !numeric) {
      throw InputError(file.string() + ":" + std::to_string(number) +
                       ": must hold 5 comma-separated finite numbers (" + kTrajectoryHeader + ")");
    }
  }
}

/// The boxes named "sectors" of the run's planner_overlays.json (what the
/// planner drew for itself); none when the run has no such file.
json sectorBoxes(const fs::path& file) {
  if (!fs::exists(file)) return json::array();
  const json overlays = readJsonFile(file);
  const std::string rule = file.string() +
                           ": boxes_W.sectors must be a list of boxes, each 6 finite numbers "
                           "(xmin ymin zmin xmax ymax zmax, metres)";
  if (!overlays.is_object()) throw InputError(rule);
  const json boxes = overlays.value("boxes_W", json::object());
  if (!boxes.is_object()) throw InputError(rule);
  const json sectors = boxes.value("sectors", json::array());
  if (!sectors.is_array()) throw InputError(rule);
  for (const json& box : sectors) {
    const bool ok =
        box.is_array() && box.size() == 6 && std::all_of(box.begin(), box.end(), [](const json& v) {
          return v.is_number() && std::isfinite(v.get<double>());
        });
    if (!ok || box[0] > box[3] || box[1] > box[4] || box[2] > box[5]) throw InputError(rule);
  }
  return sectors;
}

void validatePly(const fs::path& file) {
  try {
    readSurfacePly(file);
  } catch (const PlyError& e) {
    throw InputError(e.what());
  }
}

/// Where a run belongs in the report; empty names come from its metrics.json
/// (scene.name, planner).
struct RunPlace {
  std::string scene;
  std::string group;
};

/// Validates one run folder and describes it for the script.
json describeRun(const fs::path& root, const fs::path& dir, const RunPlace& place) {
  for (const char* name :
       {"metrics.json", "trajectory.csv", "config.resolved.yaml", "surface.ply"}) {
    if (!fs::is_regular_file(dir / name)) {
      throw InputError(dir.string() + ": missing " + name + " (a run folder holds the outputs of " +
                       "`surfscout run`)");
    }
  }
  const json metrics = readJsonFile(dir / "metrics.json");
  try {
    validateMetrics(metrics, dir / "metrics.json");
  } catch (const json::exception& e) {
    // A value the checks read as a number or a count that does not fit one.
    throw InputError((dir / "metrics.json").string() + ": " + e.what());
  }
  validateTrajectory(dir / "trajectory.csv");
  const json sectors = sectorBoxes(dir / "planner_overlays.json");
  validatePly(dir / "surface.ply");
  const bool has_low_confidence = fs::is_regular_file(dir / "low_confidence.ply");
  if (has_low_confidence) validatePly(dir / "low_confidence.ply");
  const bool has_scene_mesh = fs::is_regular_file(dir / "scene_mesh.ply");
  if (has_scene_mesh) validatePly(dir / "scene_mesh.ply");
  return json{
      {"dir", fs::relative(dir, root).generic_string()},
      {"scene",
       place.scene.empty() ? metrics.at("scene").at("name").get<std::string>() : place.scene},
      {"group", place.group.empty() ? metrics.at("planner").get<std::string>() : place.group},
      {"seed", metrics.at("seed")},
      {"sectors", sectors},
      {"has_low_confidence", has_low_confidence},
      {"has_scene_mesh", has_scene_mesh}};
}

/// Run folders of a sweep: runs/<scene>/<planner>[/<variant>]/seed_<n>/ (the
/// sweep's names, core/experiments/src/sweep_runs.cpp). The folders between the scene and the
/// seed name the group; a run placed otherwise is placed by its metrics.
/// With the sweep's plan (sweep.json), exactly the runs it counts as finished,
/// as its summary does; without one, every run folder except the sweep's
/// leftovers (.NAME.partial, NAME.failed).
json describeSweep(const fs::path& root) {
  std::vector<fs::path> dirs;
  if (fs::exists(sweepPlanFile(root))) {
    try {
      const Sweep plan = readSweepPlan(root);
      warnIncompleteRuns(plan, root, std::cerr);
      for (const SweepRun& run : plan.runs) {
        if (inspectRun(root, run) == RunState::kFinished) dirs.push_back(finalRunDir(root, run));
      }
    } catch (const SweepError& e) {
      throw InputError(e.what());
    }
  } else {
    for (const auto& entry : fs::recursive_directory_iterator(root / "runs")) {
      if (entry.is_directory() && !isRunLeftover(entry.path()) &&
          fs::is_regular_file(entry.path() / "metrics.json")) {
        dirs.push_back(entry.path());
      }
    }
  }
  if (dirs.empty()) {
    throw InputError((root / "runs").string() + ": holds no run folder (one with metrics.json)");
  }
  std::sort(dirs.begin(), dirs.end());
  json runs = json::array();
  for (const fs::path& dir : dirs) {
    std::vector<std::string> parts;
    for (const auto& part : fs::relative(dir, root / "runs")) parts.push_back(part.string());
    RunPlace place;
    if (parts.size() >= 3) {
      place.scene = parts.front();
      for (std::size_t i = 1; i + 1 < parts.size(); ++i)
        place.group += (place.group.empty() ? "" : "/") + parts[i];
    }
    runs.push_back(describeRun(root, dir, place));
  }
  return runs;
}

}  // namespace

std::string reportManifestJson(const fs::path& dir, std::size_t max_viewer_points) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    throw InputError(dir.string() + ": not a folder" + (error ? " (" + error.message() + ")" : ""));
  }
  fs::path root = fs::absolute(dir).lexically_normal();
  if (root.filename().empty()) root = root.parent_path();  // "DIR/" names DIR too
  json out{{"root", root.string()},
           {"title", root.filename().string()},
           {"max_viewer_points", max_viewer_points},
           {"sweep_files", json::array()}};
  if (fs::is_regular_file(dir / "metrics.json")) {
    out["kind"] = "run";
    out["runs"] = json::array({describeRun(dir, dir, RunPlace{})});
  } else if (fs::is_directory(dir / "runs")) {
    out["kind"] = "sweep";
    out["runs"] = describeSweep(dir);
    for (const char* name : {"summary.md", "summary.csv", "results.csv"}) {
      if (fs::is_regular_file(dir / name)) out["sweep_files"].push_back(name);
    }
  } else {
    throw InputError(dir.string() +
                     ": neither a run folder (metrics.json, from `surfscout run`) nor a sweep "
                     "folder (runs/, from `surfscout sweep`)");
  }
  return out.dump(2) + "\n";
}

}  // namespace surfscout
