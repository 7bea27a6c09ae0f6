#pragma once
// What `surfscout report` shows, found and checked: every run of a run folder
// or a sweep folder, each file the report draws from validated before anything
// is written (docs/reports.md). The report script
// (share/surfscout/report/surfscout_report.py) draws from this manifest.

#include <cstddef>
#include <filesystem>
#include <string>

namespace surfscout {

/// The manifest of `dir`'s report as JSON text: the folder's kind ("run" or
/// "sweep"), its runs with where they belong (scene, group, seed) and what
/// they hold (sectors from planner_overlays.json, low-confidence points, the
/// scene mesh), the sweep's summary files, and `max_viewer_points`. Throws
/// InputError naming the folder, file or key and the rule it breaks: neither a
/// run nor a sweep folder, a missing or malformed metrics.json,
/// trajectory.csv, planner_overlays.json or PLY.
std::string reportManifestJson(const std::filesystem::path& dir, std::size_t max_viewer_points);

}  // namespace surfscout
