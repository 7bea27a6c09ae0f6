#pragma once
// The one place that decides what the command line prints for an error and
// with which exit code, from the error's base class (surfscout/sdk/errors.hpp).

#include <exception>
#include <ostream>
#include <string>

namespace surfscout {

/// Bad input (config, mesh, file, command line): the message names it.
inline constexpr int kExitBadInput = 2;
/// A run or command failed for another reason (a plugin threw or broke the
/// SDK's contract, an internal error): nothing was written. Not 1, which is a
/// finished run with collisions.
inline constexpr int kExitRunFailed = 3;

/// A command that finished its work but has a failure to report, with its
/// results written: `run` after audited collisions, `sweep` when some runs
/// failed (the summary covers the rest), `report` when its tools are missing
/// or failed, `surfscout-conformance` when a test failed.
inline constexpr int kExitCollisions = 1;
inline constexpr int kExitRunsFailed = 1;
inline constexpr int kExitToolFailed = 1;
inline constexpr int kExitTestsFailed = 1;

struct ErrorReport {
  int exit_code = kExitRunFailed;
  std::string kind;    // "scene error", "plugin failure", ...; empty when the text says it
  std::string detail;  // the error's own text: one or more lines, no final newline

  /// "KIND: detail", or the detail alone when there is no kind.
  std::string message() const { return kind.empty() ? detail : kind + ": " + detail; }
};

/// InputError: "KIND: what" (or "what" when it has no kind), kExitBadInput.
/// MisuseError, PluginFailure: "plugin failure: what", kExitRunFailed.
/// Any other std::exception: "error: what"; anything else a plugin may throw:
/// a message saying so; both kExitRunFailed.
ErrorReport describeError(const std::exception_ptr& error);

/// For a subcommand that names itself in its messages ("surfscout tour"):
/// prints "PREFIX: detail" to `err` and returns describeError's exit code.
int reportCommandError(const std::string& prefix, const std::exception_ptr& error,
                       std::ostream& err);

}  // namespace surfscout
