#include "surfscout/experiments/report.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vector>

#include "surfscout/experiments/report_manifest.hpp"
#include "surfscout/host/error_report.hpp"
#include "surfscout/host/plugin_host.hpp"
#include "surfscout/sim/results_folder.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;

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

ReportResult writeReport(const fs::path& dir, std::size_t max_viewer_points,
                         const fs::path& python) {
  std::string manifest;
  try {
    manifest = reportManifestJson(dir, max_viewer_points);
  } catch (const InputError& e) {
    return {ReportStatus::kBadInput, e.what(), {}};
  }
  const fs::path tools = PluginHost::dataDir() / "report";
  const fs::path script = tools / "surfscout_report.py";
  const fs::path bundle = tools / "surfscout_viewer.js";
  for (const fs::path& file : {script, bundle, tools / "report_template.html"}) {
    if (!fs::is_regular_file(file)) {
      return {ReportStatus::kToolFailed,
              file.string() + " is missing: build the surfscout_report target",
              {}};
    }
  }
  // Everything new goes into hidden siblings first and replaces the old
  // report only once the script has finished; what could stop the final
  // renames is checked before anything is touched.
  const fs::path staging = dir / (std::string(".") + kAssetsName + ".tmp");
  const fs::path html_tmp = dir / ".report.html.tmp";
  const fs::path html = dir / "report.html";
  try {
    // Whether `dir` is a run's or a sweep's the manifest has just checked.
    checkResultsFolder(dir, [](const fs::path&) { return true; });
  } catch (const ResultsFolderError& e) {
    return {ReportStatus::kBadInput, e.what(), {}};
  }
  for (const fs::path& target : {html, dir / kAssetsName}) {
    const bool want_folder = target != html;
    if (fs::exists(target) && fs::is_directory(target) != want_folder) {
      return {ReportStatus::kBadInput,
              target.string() + ": exists and is not a " + (want_folder ? "folder" : "file") +
                  "; move it away",
              {}};
    }
  }
  fs::remove_all(staging);
  fs::remove_all(html_tmp);
  fs::create_directories(staging);
  fs::copy_file(bundle, staging / bundle.filename());
  const fs::path manifest_file = staging / "manifest.json";
  writeFileAtomically(manifest_file, manifest);
  const int code = runProgram({python.string(), script.string(), manifest_file.string(),
                               staging.string(), html_tmp.string()});
  if (code != 0) {
    fs::remove_all(staging);
    fs::remove(html_tmp);
    // The script names what it refuses itself, with the exit code of bad input.
    if (code == kExitBadInput) return {ReportStatus::kBadInput, "", {}};
    return {ReportStatus::kToolFailed,
            python.string() + " " + script.string() + " failed" +
                (code < 0 ? "" : " with exit code " + std::to_string(code)),
            {}};
  }
  fs::remove(manifest_file);
  fs::remove_all(dir / kAssetsName);
  fs::rename(staging, dir / kAssetsName);
  fs::rename(html_tmp, html);
  return {ReportStatus::kWritten, "", fs::absolute(html).lexically_normal()};
}

}  // namespace surfscout
