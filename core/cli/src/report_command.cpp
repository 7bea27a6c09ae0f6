#include "surfscout/cli/report_command.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/experiments/report.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/mission.hpp"

namespace surfscout {

CLI::App* addReportSubcommand(CLI::App& app, ReportOptions& options) {
  auto* report = app.add_subcommand(
      "report", "Write DIR/report.html: metrics tables, plots and a 3D viewer of a run or sweep");
  report->add_option("dir", options.dir, "A run folder (surfscout run) or a sweep folder")
      ->required();
  report
      ->add_option("--max-points", options.max_viewer_points,
                   "Surface points per run in the 3D viewer (a random subset beyond this)")
      ->capture_default_str()
      ->check(cli::integerIn(1, std::numeric_limits<std::uint32_t>::max()));
  return report;
}

int runReportCommand(const ReportOptions& options, std::ostream& out, std::ostream& err) {
  const ReportResult result =
      writeReport(options.dir, options.max_viewer_points, SURFSCOUT_REPORT_PYTHON);
  if (result.status == ReportStatus::kWritten) {
    out << "report: " << result.html.string() << "\n";
    return 0;
  }
  if (!result.message.empty()) err << "report: " << result.message << "\n";
  return result.status == ReportStatus::kBadInput ? kExitBadInput : kExitToolFailed;
}

}  // namespace surfscout
