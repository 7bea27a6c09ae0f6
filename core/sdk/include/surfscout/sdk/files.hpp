#pragma once
// Reading a file with a bound on what it may cost, and writing one so that no
// reader sees it half-written and no link planted in the folder redirects it:
// what every input and result of surfscout goes through, and what a plugin
// that loads or saves a file should use.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "surfscout/sdk/errors.hpp"

namespace surfscout {

/// A file that could not be written (a folder not writable, a disk full): the
/// message names the file and the system's reason; exit code 2, since what
/// to fix is the place the user chose.
class FileWriteError : public InputError {
 public:
  explicit FileWriteError(const std::string& message) : InputError("cannot write", message) {}
};

/// A file that cannot be read within its limit, or at all: the message names
/// the file, what it was read as, and the rule; exit code 2.
class FileReadError : public InputError {
 public:
  explicit FileReadError(const std::string& message) : InputError(message) {}
};

/// Limits of the inputs a user writes by hand or a tool writes small.
inline constexpr std::size_t kMaxTextInputBytes = std::size_t{16} << 20;  // configs, sweeps, URDF
/// What a pipe or a device may deliver when a regular file may be larger.
inline constexpr std::size_t kMaxStreamBytes = std::size_t{256} << 20;

/// Reads the whole of `file` (read as `what`, e.g. "config file"), refusing
/// more than `max_bytes`: a regular file by its size, before anything is
/// read; anything else (a pipe, a character device such as /dev/zero) by
/// stopping past `max_stream_bytes` (default: `max_bytes`). A folder or a
/// missing file is refused too. Throws FileReadError.
std::string readFileLimited(const std::filesystem::path& file, std::size_t max_bytes,
                            const std::string& what, std::size_t max_stream_bytes = 0);

/// Writes `bytes` to `file`: into a new temporary file beside it, created
/// exclusively (a link or file already at any name is never opened), then
/// renamed over `file`, which replaces a link there instead of following it.
/// On failure the temporary file is removed and `file` is as it was. Throws
/// FileWriteError.
void writeFileAtomically(const std::filesystem::path& file, std::string_view bytes);

/// Creates an empty file for a writer that takes a path (a plugin's save()):
/// a new name beside `file` (".NAME.XXXXXX"), created exclusively, and
/// returns it. The caller renames it over `file` or removes it. Throws
/// FileWriteError.
std::filesystem::path createTemporaryBeside(const std::filesystem::path& file);

}  // namespace surfscout
