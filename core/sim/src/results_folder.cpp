#include "surfscout/sim/results_folder.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace surfscout {

void checkResultsFolder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const std::string where = "results folder '" + dir.string() + "'";
  if (dir.empty()) throw ResultsFolderError("results folder: the path is empty");
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(dir, error)) && !fs::exists(dir, error)) {
    throw ResultsFolderError(where + ": a symbolic link to nothing");
  }
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error))
      throw ResultsFolderError(where + ": exists and is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
      throw ResultsFolderError(where + ": is not writable");
    }
    return;
  }
  fs::path ancestor = fs::absolute(dir, error).parent_path();
  while (!fs::exists(ancestor, error) && ancestor.has_relative_path()) {
    ancestor = ancestor.parent_path();
  }
  if (!fs::is_directory(ancestor, error)) {
    throw ResultsFolderError(where + ": cannot be created: '" + ancestor.string() +
                             "' is not a folder");
  }
  if (::access(ancestor.c_str(), W_OK | X_OK) != 0) {
    throw ResultsFolderError(where + ": cannot be created: '" + ancestor.string() +
                             "' is not writable");
  }
}

void writeFileAtomically(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace surfscout
