#include "surfscout/cli/report_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "surfscout/cli/cli_support.hpp"
#include "surfscout/experiments/report_manifest.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/mission.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;

constexpr int kExitToolFailure = 1;
constexpr const char* kAssetsName = "report_files";

/// Runs argv[0] with the given arguments, without a shell; returns its exit
/// code (-1 when it could not start or died of a signal).
int runProgram(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

}  // namespace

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
  std::string manifest;
  try {
    manifest = reportManifestJson(options.dir, options.max_viewer_points);
  } catch (const InputError& e) {
    err << "report: " << e.what() << "\n";
    return kExitBadInput;
  }
  const fs::path tools = PluginHost::dataDir() / "report";
  const fs::path script = tools / "surfscout_report.py";
  const fs::path bundle = tools / "surfscout_viewer.js";
  for (const fs::path& file : {script, bundle, tools / "report_template.html"}) {
    if (!fs::is_regular_file(file)) {
      err << "report: " << file.string() << " is missing: build the surfscout_report target\n";
      return kExitToolFailure;
    }
  }
  // Everything new goes into hidden siblings first and replaces the old
  // report only once the script has finished; what could stop the final
  // renames is checked before anything is touched.
  const fs::path& dir = options.dir;
  const fs::path staging = dir / (std::string(".") + kAssetsName + ".tmp");
  const fs::path html_tmp = dir / ".report.html.tmp";
  const fs::path html = dir / "report.html";
  try {
    checkResultsFolder(dir);
  } catch (const ResultsFolderError& e) {
    err << "report: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const fs::path& target : {html, dir / kAssetsName}) {
    const bool want_folder = target != html;
    if (fs::exists(target) && fs::is_directory(target) != want_folder) {
      err << "report: " << target.string() << ": exists and is not a "
          << (want_folder ? "folder" : "file") << "; move it away\n";
      return kExitBadInput;
    }
  }
  fs::remove_all(staging);
  fs::remove_all(html_tmp);
  fs::create_directories(staging);
  fs::copy_file(bundle, staging / bundle.filename());
  const fs::path manifest_file = staging / "manifest.json";
  writeFileAtomically(manifest_file, manifest);
  const int code = runProgram({SURFSCOUT_REPORT_PYTHON, script.string(), manifest_file.string(),
                               staging.string(), html_tmp.string()});
  if (code != 0) {
    fs::remove_all(staging);
    fs::remove(html_tmp);
    if (code == kExitBadInput) return kExitBadInput;
    err << "report: " << SURFSCOUT_REPORT_PYTHON << " " << script.string() << " failed"
        << (code < 0 ? "" : " with exit code " + std::to_string(code)) << "\n";
    return kExitToolFailure;
  }
  fs::remove(manifest_file);
  fs::remove_all(dir / kAssetsName);
  fs::rename(staging, dir / kAssetsName);
  fs::rename(html_tmp, html);
  out << "report: " << fs::absolute(dir / "report.html").lexically_normal().string() << "\n";
  return 0;
}

}  // namespace surfscout
