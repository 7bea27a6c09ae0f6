#pragma once
// `surfscout report DIR`'s work: the HTML report of a run folder or a sweep
// folder, DIR/report.html with its assets in DIR/report_files/
// (docs/reports.md). This side writes the manifest (report_manifest.hpp);
// share/surfscout/report/surfscout_report.py (Debian's matplotlib) draws the
// plots and the page, and the prebuilt three.js viewer bundle is copied beside
// it. Both are found under PluginHost::dataDir(), so the build tree and an
// installation behave the same.

#include <cstddef>
#include <filesystem>
#include <string>

namespace surfscout {

enum class ReportStatus {
  kWritten,     // report.html and report_files/ replaced by the new ones
  kBadInput,    // the folder or a file in it breaks a rule; nothing was changed
  kToolFailed,  // the report tools are missing or failed; nothing was changed
};

struct ReportResult {
  ReportStatus status = ReportStatus::kToolFailed;
  /// What went wrong, naming the folder, file or key and the rule; empty when
  /// the script reported it itself. kWritten: empty.
  std::string message;
  std::filesystem::path html;  // kWritten: the report, absolute
};

/// Writes the report of `dir` (at most `max_viewer_points` surface points per
/// run in the viewer), running the report script with `python`. Everything new
/// goes into hidden siblings first and replaces the old report only once the
/// script has finished; what could stop the final renames is checked before
/// anything is touched.
ReportResult writeReport(const std::filesystem::path& dir, std::size_t max_viewer_points,
                         const std::filesystem::path& python);

}  // namespace surfscout
