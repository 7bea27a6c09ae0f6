#pragma once
// The log of one run: every line goes to log.txt (kept in memory until the
// results are written), and all but the planner's per-call lines also to
// the terminal.
//
// Thread safety: one caller at a time.

#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>

#include <spdlog/fmt/fmt.h>

namespace spdlog {
class logger;
namespace sinks {
template <class Mutex>
class ostream_sink;
}
}  // namespace spdlog

namespace surfscout {

class MissionLog {
 public:
  MissionLog();
  ~MissionLog();
  MissionLog(const MissionLog&) = delete;
  MissionLog& operator=(const MissionLog&) = delete;

  void info(const std::string& text);
  void warn(const std::string& text);
  /// To log.txt only: what a planner author reads first when a run goes
  /// wrong, too much for the terminal.
  void fileOnly(const std::string& text);

  template <class Arg, class... Args>
  void info(fmt::format_string<Arg, Args...> format, Arg&& arg, Args&&... args) {
    info(fmt::format(format, std::forward<Arg>(arg), std::forward<Args>(args)...));
  }
  template <class Arg, class... Args>
  void warn(fmt::format_string<Arg, Args...> format, Arg&& arg, Args&&... args) {
    warn(fmt::format(format, std::forward<Arg>(arg), std::forward<Args>(args)...));
  }

  /// Everything logged so far, as log.txt holds it.
  std::string text();

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::sinks::ostream_sink<std::mutex>> file_sink_;
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace surfscout
