#pragma once
// `surfscout report DIR`: the HTML report of a run folder or a sweep folder,
// DIR/report.html with its assets in DIR/report_files/ (docs/reports.md).
//
// This side finds the runs, validates every file it will show and writes a
// manifest; share/surfscout/report/surfscout_report.py (Debian's matplotlib)
// draws the plots and the page, and the prebuilt three.js viewer bundle is
// copied beside it. Both are found under PluginHost::dataDir(), so the build
// tree and an installation behave the same.

#include <CLI/CLI.hpp>

#include <cstddef>
#include <filesystem>
#include <iostream>

namespace surfscout {

struct ReportOptions {
  std::filesystem::path dir;               // a run folder or a sweep folder
  std::size_t max_viewer_points = 200000;  // per run, the viewer's surface points
};

/// Declares the `report` subcommand and its flags on `app`, bound to `options`
/// (which must outlive parsing).
CLI::App* addReportSubcommand(CLI::App& app, ReportOptions& options);

/// Writes the report and prints its path to `out`. Returns 0; 2 after printing
/// to `err` a message naming the folder, file or key and the rule it breaks
/// (neither a run nor a sweep folder, a missing or malformed file); 1 when the
/// report tools are missing or fail. report.html and report_files/ are
/// replaced only once the new ones are complete.
int runReportCommand(const ReportOptions& options, std::ostream& out = std::cout,
                     std::ostream& err = std::cerr);

}  // namespace surfscout
