#include "surfscout/sdk/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace surfscout {
namespace {

namespace fs = std::filesystem;

std::string reason(int error) { return std::strerror(error); }

/// mkstemp in `file`'s folder: O_CREAT | O_EXCL, so nothing already there,
/// link or not, is reused. Returns the open descriptor and fills `tmp`.
int openTemporaryBeside(const fs::path& file, fs::path& tmp) {
  std::string name = (file.parent_path() / ("." + file.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) {
    throw FileWriteError(file.string() +
                         ": cannot create a temporary file beside it: " + reason(errno));
  }
  // mkstemp creates 0600; results are for everyone who may read the folder.
  ::fchmod(fd, 0644);
  tmp = name;
  return fd;
}

void fail(const fs::path& file, const fs::path& tmp, const std::string& what, int error) {
  ::unlink(tmp.c_str());
  throw FileWriteError(file.string() + ": " + what + ": " + reason(error));
}

std::string megabytes(std::size_t bytes) {
  return std::to_string((bytes + (1 << 20) - 1) >> 20) + " MiB";
}

}  // namespace

std::string readFileLimited(const fs::path& file, std::size_t max_bytes, const std::string& what,
                            std::size_t max_stream_bytes) {
  if (max_stream_bytes == 0) max_stream_bytes = max_bytes;
  const auto refuse = [&](const std::string& rule) {
    return FileReadError(file.string() + ": " + rule + " (read as a " + what + ")");
  };
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) throw refuse("file does not exist");
    throw refuse("cannot open the file: " + reason(errno));
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0 || S_ISDIR(info.st_mode)) {
    ::close(fd);
    throw refuse("is a folder, not a file");
  }
  // Opened non-blocking so that a FIFO without a writer cannot hang the open;
  // reads block again, as for any file.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  if (S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) > max_bytes) {
    ::close(fd);
    throw refuse("has " + megabytes(static_cast<std::size_t>(info.st_size)) + "; the limit is " +
                 megabytes(max_bytes));
  }
  const std::size_t limit = S_ISREG(info.st_mode) ? max_bytes : max_stream_bytes;
  std::string text;
  if (S_ISREG(info.st_mode)) text.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw refuse("cannot be read: " + reason(error));
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > limit) {
      ::close(fd);
      throw refuse("goes on past the limit of " + megabytes(limit) +
                   (S_ISREG(info.st_mode) ? " (it grew while read)" : " (a device or a pipe)"));
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

void writeFileAtomically(const fs::path& file, std::string_view bytes) {
  fs::path tmp;
  const int fd = openTemporaryBeside(file, tmp);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      fail(file, tmp, "write failed", error);
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  if (::close(fd) != 0) fail(file, tmp, "write failed", errno);
  if (::rename(tmp.c_str(), file.c_str()) != 0) fail(file, tmp, "cannot replace it", errno);
}

fs::path createTemporaryBeside(const fs::path& file) {
  fs::path tmp;
  ::close(openTemporaryBeside(file, tmp));
  return tmp;
}

}  // namespace surfscout
