#include "surfscout/experiments/slurm.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "surfscout/sim/results_folder.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;

void writeScript(const fs::path& file, const std::string& text) {
  writeFileAtomically(file, text);
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
}

/// An sbatch filename pattern naming `file` literally: sbatch replaces
/// %-sequences (%A, %a, %j, ...) in --output, and "%%" is its literal '%'.
std::string literalPattern(const std::string& file) {
  std::string out;
  for (const char c : file) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

}  // namespace

std::string shellQuote(const std::string& text) {
  const bool has_control = std::any_of(text.begin(), text.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (!has_control) {
    std::string out = "'";
    for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  }
  // bash's $'...' keeps a newline or a tab in the name without a line break
  // in the script; every byte that is not plain text becomes \xHH.
  std::string out = "$'";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\\' || c == '\'') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out + "'";
}

void emitSlurm(const Sweep& sweep, const fs::path& out_dir, std::optional<int> jobs) {
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const fs::path logs = out_dir / "slurm";
  fs::create_directories(logs);
  std::ostringstream array;
  array << "#!/bin/bash\n"
        << "# surfscout sweep '" << sweep.name << "': " << sweep.runs.size()
        << " runs, one array task each; written by `surfscout sweep --emit slurm`.\n"
        << "# Queue it with submit.sh beside it, which also queues the summary. A task whose\n"
        << "# run already finished exits at once, so resubmitting resumes the sweep.\n"
        << "#SBATCH --job-name=surfscout-" << sweep.name << "\n"
        << "#SBATCH --array=0-" << sweep.runs.size() - 1;
  if (jobs) array << "%" << *jobs;
  array << "\n#SBATCH --cpus-per-task=1\n"
        << "#\n# task  run\n";
  for (const SweepRun& run : sweep.runs) {
    array << "# " << std::setw(4) << run.index << "  " << run.dir.string() << "\n";
  }
  array << "exec " << shellQuote(exe.string()) << " sweep --out " << shellQuote(out_dir.string())
        << " --run-index \"$SLURM_ARRAY_TASK_ID\"\n";
  writeScript(out_dir / "sweep.sbatch", array.str());

  std::ostringstream aggregate;
  aggregate << "#!/bin/bash\n"
            << "# Aggregates the sweep's results once its array job has ended (see submit.sh).\n"
            << "#SBATCH --job-name=surfscout-" << sweep.name << "-summary\n"
            << "exec " << shellQuote(exe.string()) << " sweep --aggregate "
            << shellQuote(out_dir.string()) << "\n";
  writeScript(out_dir / "aggregate.sbatch", aggregate.str());

  // The folder's path is the user's and may hold anything a file name can
  // ($, quotes, %, newlines): it appears only shell-quoted, in submit.sh's
  // arguments, never in an #SBATCH line (which sbatch does not unquote).
  const auto output = [&](const char* pattern) {
    return shellQuote("--output=" + literalPattern((logs / "").string()) + pattern);
  };
  std::ostringstream submit;
  submit << "#!/bin/bash\n"
         << "# Queues the sweep's job array, then its aggregation after every task has ended\n"
         << "# (whether it finished or not). Arguments go to both sbatch calls, e.g.\n"
         << "# --partition=P --time=4:00:00.\n"
         << "set -eu\n"
         << "array=$(sbatch --parsable " << output("%A_%a.out") << " \"$@\" "
         << shellQuote((out_dir / "sweep.sbatch").string()) << ")\n"
         << "array=${array%%;*}\n"
         << "summary=$(sbatch --parsable " << output("aggregate_%j.out")
         << " \"$@\" --dependency=afterany:\"$array\" "
         << shellQuote((out_dir / "aggregate.sbatch").string()) << ")\n"
         << "printf '%s %s\\n' \"queued array job $array (" << sweep.runs.size()
         << " tasks) and summary job ${summary%%;*}:\" "
         << shellQuote((out_dir / "summary.md").string()) << "\n";
  writeScript(out_dir / "submit.sh", submit.str());
  std::cout << "wrote " << (out_dir / "sweep.sbatch").string() << " (" << sweep.runs.size()
            << " array tasks), " << (out_dir / "aggregate.sbatch").string() << " and "
            << (out_dir / "submit.sh").string()
            << "\nqueue them with: " << shellQuote((out_dir / "submit.sh").string()) << "\n";
}

}  // namespace surfscout
