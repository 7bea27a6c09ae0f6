#pragma once
// What every fuzz target shares: the input as a file (the readers under test
// take paths, as users give them), and the rule that only InputError may
// escape a reader: anything else, a crash, a hang or a sanitizer report is a
// finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace surfscout::fuzz {

/// Writes the input to one file per process (libFuzzer runs inputs one at a
/// time in a process) and returns its path.
inline std::filesystem::path asFile(const std::uint8_t* data, std::size_t size,
                                    const char* extension) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("surfscout_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

inline std::string asText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace surfscout::fuzz
