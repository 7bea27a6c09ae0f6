#pragma once
// A run's results folder: checked before the run, written only when it ends,
// each file through a temporary file and a rename.

#include <filesystem>
#include <string>

#include "surfscout/sdk/errors.hpp"

namespace surfscout {

/// A results folder that cannot be used: the message names the folder and why.
class ResultsFolderError : public InputError {
 public:
  explicit ResultsFolderError(const std::string& message) : InputError("--out", message) {}
};

/// Checks, without creating anything, that results can be written to `dir`:
/// it is a writable folder, or its nearest existing ancestor is one, so that a
/// bad results folder fails before a run, not after it. Throws
/// ResultsFolderError when `dir` is empty, exists and is not a folder, or
/// cannot be created.
void checkResultsFolder(const std::filesystem::path& dir);

/// Writes `text` to `file` through a temporary file and a rename, so readers
/// never see a half-written file.
void writeFileAtomically(const std::filesystem::path& file, const std::string& text);

}  // namespace surfscout
