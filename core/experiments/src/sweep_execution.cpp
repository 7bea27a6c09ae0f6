#include "surfscout/experiments/sweep_execution.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <system_error>
#include <thread>

#include "surfscout/experiments/sweep_plan.hpp"
#include "surfscout/experiments/sweep_runs.hpp"
#include "surfscout/host/error_report.hpp"
#include "surfscout/sdk/timing.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr auto kPollInterval = std::chrono::milliseconds(200);
constexpr const char* kConsoleFileName = "console.txt";  // the child's stdout and stderr

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Starts `exe args` in `cwd` with stdin from /dev/null and stdout and stderr
/// into `console`. The child is killed when this process dies, so that a sweep
/// killed with -9 leaves no run writing into a partial folder that the next
/// attempt deletes. Call from the main thread: the death signal follows the
/// thread that forked.
pid_t spawn(const fs::path& exe, const std::vector<std::string>& args, const fs::path& cwd,
            const fs::path& console) {
  std::vector<std::string> texts{exe.string()};
  texts.insert(texts.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& t : texts) argv.push_back(t.data());
  argv.push_back(nullptr);
  const std::string cwd_text = cwd.string();
  const int out =
      ::open(console.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (out < 0) throw std::system_error(errno, std::generic_category(), "open " + console.string());
  const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    static constexpr char kExecFailed[] = "surfscout sweep: cannot start the run\n";
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    if (in < 0 || ::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(out, 2) < 0 ||
        ::chdir(cwd_text.c_str()) != 0) {
      ::_exit(127);
    }
    ::execv(argv[0], argv.data());
    [[maybe_unused]] const auto written = ::write(2, kExecFailed, sizeof kExecFailed - 1);
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(out);
  if (in >= 0) ::close(in);
  if (pid < 0) throw std::system_error(fork_errno, std::generic_category(), "fork");
  return pid;
}

std::string describeStatus(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

/// `surfscout run` exits 0, or 1 after writing the results of a run with
/// collisions; anything else is a failure whatever it left behind.
bool exitedByItself(int status) {
  return WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 1);
}

/// One child run: prepared, started, and completed into its final or failed folder.
class RunProcess {
 public:
  RunProcess(const fs::path& exe, const fs::path& out_dir, const Sweep& sweep, const SweepRun& run)
      : out_dir_(out_dir), run_(run), start_(Clock::now()) {
    const fs::path partial = partialRunDir(out_dir, run);
    std::vector<std::string> command{exe.string()};
    const auto args = runArguments(run, partial);
    command.insert(command.end(), args.begin(), args.end());
    prepareRun(out_dir, run, command);
    pid_ = spawn(exe, args, sweep.base_dir, partial / kConsoleFileName);
  }

  pid_t pid() const { return pid_; }
  double elapsedSeconds() const { return secondsSince(start_); }

  /// Moves the folder into place; returns whether the run finished, and a
  /// one-line account.
  std::pair<bool, std::string> complete(int status) const {
    const bool ok = completeRun(out_dir_, run_, exitedByItself(status));
    std::ostringstream line;
    line << run_.dir.string() << ": ";
    if (ok) {
      line << "finished in " << std::fixed << std::setprecision(1) << elapsedSeconds() << " s";
    } else {
      line << "FAILED (" << describeStatus(status) << "); see "
           << (failedRunDir(out_dir_, run_) / kConsoleFileName).string();
    }
    return {ok, line.str()};
  }

 private:
  fs::path out_dir_;
  SweepRun run_;
  Clock::time_point start_;
  pid_t pid_ = -1;
};

/// Runs done out of all, with an ETA from the mean wall time of the runs this
/// invocation completed: a bar redrawn on stderr, or one line per run.
class Progress {
 public:
  Progress(std::size_t total, std::size_t done, std::size_t jobs, bool bar)
      : total_(total), done_(done), jobs_(jobs), bar_(bar), start_(Clock::now()) {}

  /// After `run` left `running`: one line with the ETA of the rest.
  void runEnded(bool ok, double wall_s, const std::string& line,
                const std::deque<RunProcess>& running, std::size_t pending) {
    ++done_;
    if (!ok) ++failed_;
    walls_s_.push_back(wall_s);
    clearBar();
    std::fprintf(stderr, "[%zu/%zu] %s", done_, total_, line.c_str());
    if (done_ < total_) std::fprintf(stderr, "; ETA %s", eta(running, pending).c_str());
    std::fputs("\n", stderr);
  }

  void draw(const std::deque<RunProcess>& running, std::size_t pending) {
    if (!bar_) return;
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done_ / total_) : width;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu runs, %zu running, %zu failed, elapsed %s, ETA %s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done_,
                 total_, running.size(), failed_, formatDuration(secondsSince(start_)).c_str(),
                 eta(running, pending).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

  void close() { clearBar(); }

 private:
  std::string eta(const std::deque<RunProcess>& running, std::size_t pending) const {
    if (walls_s_.empty()) return "--";
    const double mean_s = std::accumulate(walls_s_.begin(), walls_s_.end(), 0.0) /
                          static_cast<double>(walls_s_.size());
    double work_s = static_cast<double>(pending) * mean_s;
    for (const auto& r : running) work_s += std::max(0.0, mean_s - r.elapsedSeconds());
    // The last runs keep fewer than `jobs` slots busy.
    const std::size_t slots = std::clamp<std::size_t>(running.size() + pending, 1, jobs_);
    return formatDuration(work_s / static_cast<double>(slots));
  }

  void clearBar() {
    if (drawn_) std::fputs("\r\033[K", stderr);
    drawn_ = false;
  }

  std::size_t total_;
  std::size_t done_;
  std::size_t failed_ = 0;
  std::size_t jobs_;
  bool bar_;
  bool drawn_ = false;
  Clock::time_point start_;
  std::vector<double> walls_s_;
};

}  // namespace

bool isSweepFolder(const fs::path& out_dir) {
  return fs::exists(sweepPlanFile(out_dir)) || fs::is_directory(out_dir / "runs");
}

FolderLock lockSweepFolder(const fs::path& out_dir) {
  return FolderLock(out_dir,
                    "another `surfscout sweep` is working on this folder; wait for it or pass "
                    "another --out");
}

void checkNoForeignRuns(const Sweep& sweep, const fs::path& out_dir) {
  std::vector<std::string> foreign;
  for (const SweepRun& run : sweep.runs) {
    if (inspectRun(out_dir, run) == RunState::kForeign) {
      foreign.push_back(finalRunDir(out_dir, run).string());
    }
  }
  if (foreign.empty()) return;
  std::string message = out_dir.string() + ": " + std::to_string(foreign.size()) +
                        " finished run(s) were made with another seed, config or set; delete "
                        "them or pass another --out:";
  for (const auto& dir : foreign) message += "\n  " + dir;
  throw SweepError(message);
}

void listRuns(const Sweep& sweep, const fs::path& out_dir) {
  std::map<RunState, std::size_t> counts;
  std::ostringstream lines;
  for (const SweepRun& run : sweep.runs) {
    const RunState state = inspectRun(out_dir, run);
    ++counts[state];
    lines << std::setw(5) << run.index << "  " << std::left << std::setw(12) << toString(state)
          << std::right << run.dir.string() << "  (" << run.config.filename().string() << ")\n";
  }
  std::cout << "sweep " << sweep.name << ": " << sweep.runs.size() << " runs in "
            << out_dir.string() << " (";
  bool first = true;
  for (const auto& [state, n] : counts) {
    std::cout << (first ? "" : ", ") << n << " " << toString(state);
    first = false;
  }
  std::cout << ")\n" << lines.str();
}

std::size_t runPending(const Sweep& sweep, const fs::path& out_dir, int jobs, bool bar) {
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  std::deque<const SweepRun*> pending;
  for (const SweepRun& run : sweep.runs) {
    if (inspectRun(out_dir, run) != RunState::kFinished) pending.push_back(&run);
  }
  const std::size_t finished_before = sweep.runs.size() - pending.size();
  std::cerr << "sweep " << sweep.name << ": " << sweep.runs.size() << " runs, " << finished_before
            << " already finished, " << pending.size() << " to run, " << jobs << " at a time, in "
            << out_dir.string() << "\n";
  Progress progress(sweep.runs.size(), finished_before, static_cast<std::size_t>(jobs), bar);
  std::deque<RunProcess> running;
  std::size_t failed = 0;
  while (!pending.empty() || !running.empty()) {
    while (running.size() < static_cast<std::size_t>(jobs) && !pending.empty()) {
      running.emplace_back(exe, out_dir, sweep, *pending.front());
      pending.pop_front();
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid(), &status, WNOHANG);
      if (done == 0) {
        ++it;
        continue;
      }
      if (done < 0) throw std::system_error(errno, std::generic_category(), "waitpid");
      const auto [ok, line] = it->complete(status);
      const double wall_s = it->elapsedSeconds();
      if (!ok) ++failed;
      it = running.erase(it);
      progress.runEnded(ok, wall_s, line, running, pending.size());
      reaped = true;
    }
    progress.draw(running, pending.size());
    if (!reaped) std::this_thread::sleep_for(kPollInterval);
  }
  progress.close();
  return failed;
}

int runOne(const fs::path& out_dir, std::size_t index) {
  const Sweep sweep = readSweepPlan(out_dir);
  if (index >= sweep.runs.size()) {
    std::cerr << "--run-index " << index << ": out of range; " << sweepPlanFile(out_dir).string()
              << " has runs 0 to " << sweep.runs.size() - 1 << "\n";
    return kExitBadInput;
  }
  const SweepRun& run = sweep.runs[index];
  if (inspectRun(out_dir, run) == RunState::kFinished) {
    std::cout << "run " << index << " " << run.dir.string() << ": already finished\n";
    return 0;
  }
  const RunProcess process(fs::read_symlink("/proc/self/exe"), out_dir, sweep, run);
  int status = 0;
  while (::waitpid(process.pid(), &status, 0) < 0) {
    if (errno != EINTR) throw std::system_error(errno, std::generic_category(), "waitpid");
  }
  const auto [ok, line] = process.complete(status);
  std::cout << "run " << index << " " << line << "\n";
  return ok ? 0 : kExitRunsFailed;
}

}  // namespace surfscout
