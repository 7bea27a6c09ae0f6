#pragma once
// The one place that decides what the command line prints for an error and
// with which exit code, from the error's base class (surfscout/sdk/errors.hpp).

#include <exception>
#include <string>

namespace surfscout {

/// Bad input (config, mesh, file, command line): the message names it.
inline constexpr int kExitBadInput = 2;
/// A run or command failed for another reason (a plugin threw or broke the
/// SDK's contract, an internal error): nothing was written. Not 1, which is a
/// finished run with collisions.
inline constexpr int kExitRunFailed = 3;

struct ErrorReport {
  int exit_code = kExitRunFailed;
  std::string message;  // one or more lines, without the final newline
};

/// InputError: "KIND: what" (or "what" when it has no kind), kExitBadInput.
/// MisuseError, PluginFailure: "plugin failure: what", kExitRunFailed.
/// Any other std::exception: "error: what"; anything else a plugin may throw:
/// a message saying so; both kExitRunFailed.
ErrorReport describeError(const std::exception_ptr& error);

/// Whether `error` is bad input (an InputError).
bool isInputError(const std::exception_ptr& error);

}  // namespace surfscout
